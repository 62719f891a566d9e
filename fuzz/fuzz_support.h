// Shared by the libFuzzer targets of fuzz/ (docs/fuzzing.md): the one rule every target checks
// is that bad input is refused with sloshdock::InputError (docs/design.md rule 4). A target catches
// InputError only; any other exception escapes to libFuzzer (reported as a crash), and a failed
// FUZZ_CHECK (a broken invariant of an accepted input) aborts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sloshdock/common/error.h"

namespace sloshdock::fuzz {

inline std::string AsString(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `body`, swallowing InputError (the project's bad-input channel) and nothing else.
template <class Body>
void RefusingBadInput(Body&& body) {
  try {
    body();
  } catch (const InputError&) {
  }
}

// Splits `text` at the first occurrence of `separator`: the part before it goes to *head and
// the rest to *tail ("" when the separator is absent).
inline void SplitAt(const std::string& text, const std::string& separator, std::string* head,
                    std::string* tail) {
  const std::size_t at = text.find(separator);
  if (at == std::string::npos) {
    *head = text;
    tail->clear();
  } else {
    *head = text.substr(0, at);
    *tail = text.substr(at + separator.size());
  }
}

}  // namespace sloshdock::fuzz

// An invariant of an accepted input; a failure is a finding (abort with the condition).
#define FUZZ_CHECK(cond, message)                                                          \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "FUZZ_CHECK failed: %s (%s) at %s:%d\n", #cond, message, __FILE__, \
                   __LINE__);                                                              \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)
