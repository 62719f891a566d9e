// Identity of a text (a file's content in a job's resume fingerprint): FNV-1a, 64 bits.
#pragma once

#include <string>

namespace sloshdock {

// 16 lower-case hex digits of the FNV-1a 64-bit hash of `text`.
std::string ContentHash(const std::string& text);

}  // namespace sloshdock
