// Running the sloshdock program from tests, as a user would.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sloshdock::testing {

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `sloshdock <arguments>` with stdout and stderr sent to files in `dir`; returns the exit
// status (-1 if the program did not exit normally). `environment` ("NAME=value ...", may be
// empty) is added to the program's environment.
inline int RunCli(const std::filesystem::path& dir, const std::string& arguments,
                  const std::string& environment = "") {
  const std::string command = (environment.empty() ? "" : "env " + environment + " ") +
                              std::string(SLOSHDOCK_CLI_PATH) + " " + arguments + " > " +
                              (dir / "stdout").string() + " 2> " + (dir / "stderr").string();
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A fresh temporary folder named after the running test and this process (ctest runs the same
// test at once under several environments, tests/CMakeLists.txt).
inline std::filesystem::path FreshTestFolder(const std::string& prefix) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
       std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace sloshdock::testing
