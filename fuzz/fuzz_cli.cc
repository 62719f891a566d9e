// The command line (CLI11 through the real command tree, apps/sloshdock/commands.h
// RegisterCommands): the input is an argv vector, its arguments separated by NUL bytes (at most
// 64), parsed with every command's callback taken out (kept, not run), so that options are parsed, converted and
// checked, and nothing runs. A parse error (CLI::ParseError, the CLI's bad-input channel, which
// main() turns into its usage message and exit code) is formatted as main() formats it, into a
// string; InputError is the project's. Anything else is a finding.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "fuzz_support.h"

namespace {

// The commands keep their option values in objects their callbacks own (a shared_ptr captured by
// the lambda), so a callback is moved out of its command and kept alive, not destroyed.
// CLI11 2.1 has no getter for it: a member pointer formed in a derived class reaches the
// protected member.
struct CallbackAccess : CLI::App {
  static std::function<void()> CLI::App::*Final() { return &CallbackAccess::final_callback_; }
};

// Moves the callbacks of `app` and of its subcommands, recursively, into *kept.
void TakeCallbacks(CLI::App* app, std::vector<std::function<void()>>* kept) {
  std::function<void()>& callback = app->*CallbackAccess::Final();
  kept->push_back(std::move(callback));
  callback = nullptr;
  for (CLI::App* sub : app->get_subcommands([](CLI::App*) { return true; })) TakeCallbacks(sub, kept);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args = {"sloshdock"};
  std::string rest = sloshdock::fuzz::AsString(data, size);
  const std::string nul(1, '\0');
  while (!rest.empty() && args.size() <= 64) {
    std::string arg;
    sloshdock::fuzz::SplitAt(rest, nul, &arg, &rest);
    args.push_back(arg);
  }
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);

  std::vector<std::function<void()>> callbacks;
  CLI::App app;
  sloshdock::cli::RegisterCommands(&app);
  TakeCallbacks(&app, &callbacks);
  sloshdock::fuzz::RefusingBadInput([&]() {
    try {
      app.parse(static_cast<int>(args.size()), argv.data());
    } catch (const CLI::ParseError& e) {
      std::ostringstream out, err;
      app.exit(e, out, err);
    }
  });
  return 0;
}
