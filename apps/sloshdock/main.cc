// sloshdock command-line tool. A thin layer over the library: each command parses its options,
// calls the library and writes files. Bad input (InputError) is reported once, here, as one line.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>

#include "commands.h"
#include "sloshdock/eval/process_group.h"
#include "sloshdock/common/error.h"

int main(int argc, char** argv) {
  // A write past a file size limit (ulimit -f) fails with EFBIG instead of killing the program
  // with SIGXFSZ, so that it is reported as one line like a full disk (WriteFileAtomically).
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app;
  sloshdock::cli::RegisterCommands(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const sloshdock::InputError& e) {
    // Under mpirun every rank meets the same bad input: rank 0 alone reports it.
    if (sloshdock::eval::ProcessGroup::Get().is_writer()) std::fprintf(stderr, "sloshdock: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
