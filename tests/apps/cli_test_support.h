// Running the sloshdock program from tests, as a user would.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/ptrace.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

// Skips a test that needs a command or a method of the RL layer (train, eval-policy, stabilize,
// the policies of eval), which a build with SLOSHDOCK_WITH_TORCH=OFF leaves out.
#if defined(SLOSHDOCK_TEST_HAVE_RL)
#define SLOSHDOCK_SKIP_WITHOUT_RL() \
  do {                              \
  } while (0)
#else
#define SLOSHDOCK_SKIP_WITHOUT_RL() \
  GTEST_SKIP() << "needs the RL layer (a build with SLOSHDOCK_WITH_TORCH=ON)"
#endif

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

// The argument vector of `sloshdock <arguments>` (split at blanks; no quoting) for execv, made
// before fork so that the child only execs.
class CliArgv {
 public:
  explicit CliArgv(const std::string& arguments) {
    std::istringstream in(arguments);
    for (std::string word; in >> word;) words_.push_back(word);
    argv_.push_back(program_);
    for (std::string& word : words_) argv_.push_back(word.data());
    argv_.push_back(nullptr);
  }
  CliArgv(const CliArgv&) = delete;
  CliArgv& operator=(const CliArgv&) = delete;
  const char* program() const { return program_; }
  char* const* data() { return argv_.data(); }

 private:
  inline static char program_[] = SLOSHDOCK_CLI_PATH;
  std::vector<std::string> words_;
  std::vector<char*> argv_;  // points into words_, which is not changed after construction
};

// Starts `sloshdock <arguments>` (split at spaces; no quoting) in the background, in the
// working folder `dir`, with stdout and stderr sent to files in `dir`, and returns its process
// id (WaitCli waits for it).
inline pid_t StartCli(const std::filesystem::path& dir, const std::string& arguments) {
  const std::filesystem::path absolute = std::filesystem::absolute(dir);
  const std::string work = absolute.string();
  const std::string out = (absolute / "stdout").string(), err = (absolute / "stderr").string();
  CliArgv argv(arguments);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // Child: only async-signal-safe calls from here to exec.
  if (::chdir(work.c_str()) != 0) ::_exit(127);
  const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (out_fd < 0 || err_fd < 0 || ::dup2(out_fd, 1) < 0 || ::dup2(err_fd, 2) < 0) ::_exit(127);
  ::execv(argv.program(), argv.data());
  ::_exit(127);
}

// How a started program ended.
struct CliEnd {
  bool exited = false;  // exited normally with `status`
  int status = -1;
  int signal = 0;       // else killed by this signal
};

// Waits for a started program.
inline CliEnd WaitCli(pid_t pid) {
  int raw = 0;
  while (::waitpid(pid, &raw, 0) < 0) {
    if (errno != EINTR) return {};
  }
  CliEnd end;
  end.exited = WIFEXITED(raw);
  end.status = end.exited ? WEXITSTATUS(raw) : -1;
  end.signal = WIFSIGNALED(raw) ? WTERMSIG(raw) : 0;
  return end;
}

// Runs `sloshdock <arguments>` as StartCli does, traced (ptrace, its threads too, not its child
// programs), and kills it with SIGKILL as its `kill_at`-th rename(2) begins: its files are then
// as a kill in the middle of a write leaves them (the temporary complete, the file not yet
// replaced). kill_at 0: runs to its end. `renames` (may be null) counts the renames begun.
// Returns how it ended; `traced` (may be null) tells whether tracing worked (ptrace may be
// forbidden: then nothing ran).
inline CliEnd RunCliKilledAtRename(const std::filesystem::path& dir, const std::string& arguments, int kill_at,
                                   int* renames, bool* traced) {
  if (renames != nullptr) *renames = 0;
  if (traced != nullptr) *traced = false;
  const std::filesystem::path absolute = std::filesystem::absolute(dir);
  const std::string work = absolute.string();
  const std::string out = (absolute / "stdout").string(), err = (absolute / "stderr").string();
  CliArgv argv(arguments);
  // The environment, with LeakSanitizer off in a sanitized build: it stops the program's threads
  // with ptrace itself at exit, which fails under a tracer ("LeakSanitizer has encountered a
  // fatal error"). The untraced runs of the same commands keep the leak check.
  std::vector<std::string> environment;
  bool asan_options = false;
  for (char** entry = environ; *entry != nullptr; ++entry) {
    environment.emplace_back(*entry);
    if (environment.back().rfind("ASAN_OPTIONS=", 0) == 0) {
      environment.back() += ":detect_leaks=0";
      asan_options = true;
    }
  }
  if (!asan_options) environment.emplace_back("ASAN_OPTIONS=detect_leaks=0");
  std::vector<char*> envp;
  for (std::string& entry : environment) envp.push_back(entry.data());
  envp.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: only async-signal-safe calls from here to exec, which stops it for the tracer.
    const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (::chdir(work.c_str()) != 0 || out_fd < 0 || err_fd < 0 || ::dup2(out_fd, 1) < 0 || ::dup2(err_fd, 2) < 0 ||
        ::ptrace(PTRACE_TRACEME, 0, nullptr, nullptr) != 0) {
      ::_exit(126);
    }
    ::execve(argv.program(), argv.data(), envp.data());
    ::_exit(127);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid || !WIFSTOPPED(status) ||
      ::ptrace(PTRACE_SETOPTIONS, pid, nullptr,
               PTRACE_O_TRACESYSGOOD | PTRACE_O_TRACECLONE | PTRACE_O_EXITKILL) != 0) {
    ::kill(pid, SIGKILL);
    return WaitCli(pid);
  }
  if (traced != nullptr) *traced = true;
  ::ptrace(PTRACE_SYSCALL, pid, nullptr, nullptr);
  // Every stop of every thread: a system call's entry or exit, a new thread, a signal.
  int count = 0;
  CliEnd end;
  for (;;) {
    const pid_t tid = ::waitpid(-1, &status, __WALL);
    if (tid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (WIFEXITED(status) || WIFSIGNALED(status)) {
      if (tid != pid) continue;
      end.exited = WIFEXITED(status);
      end.status = end.exited ? WEXITSTATUS(status) : -1;
      end.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      break;
    }
    if (!WIFSTOPPED(status)) continue;
    int deliver = 0;
    const int signal = WSTOPSIG(status);
    if (signal == (SIGTRAP | 0x80)) {
      __ptrace_syscall_info info{};
      if (::ptrace(PTRACE_GET_SYSCALL_INFO, tid, sizeof info, &info) > 0 && info.op == PTRACE_SYSCALL_INFO_ENTRY &&
          (info.entry.nr == SYS_rename || info.entry.nr == SYS_renameat || info.entry.nr == SYS_renameat2)) {
        // A fatal signal pending at a system call's entry stop cancels the call.
        if (++count == kill_at) ::kill(pid, SIGKILL);
      }
    } else if (signal != SIGTRAP && signal != SIGSTOP) {
      deliver = signal;  // the program's own signals go on (SIGSTOP: a new thread's first stop)
    }
    ::ptrace(PTRACE_SYSCALL, tid, nullptr, reinterpret_cast<void*>(static_cast<long>(deliver)));
  }
  if (renames != nullptr) *renames = count;
  return end;
}

// Runs `sloshdock <arguments>` to its end in the working folder `dir` under a file size limit
// [bytes] (setrlimit RLIMIT_FSIZE, as `ulimit -f`): a write past it fails as on a full disk.
// Its stderr goes through a pipe (which the limit does not apply to) into `dir`/stderr, its
// stdout to /dev/null.
inline CliEnd RunCliWithFileSizeLimit(const std::filesystem::path& dir, const std::string& arguments,
                                      long long file_size_limit) {
  const std::string work = std::filesystem::absolute(dir).string();
  CliArgv argv(arguments);
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: only async-signal-safe calls from here to exec.
    const int null_fd = ::open("/dev/null", O_WRONLY);
    const rlimit limit{static_cast<rlim_t>(file_size_limit), static_cast<rlim_t>(file_size_limit)};
    if (::chdir(work.c_str()) != 0 || null_fd < 0 || ::dup2(null_fd, 1) < 0 || ::dup2(pipe_fds[1], 2) < 0 ||
        ::close(pipe_fds[0]) != 0 || ::setrlimit(RLIMIT_FSIZE, &limit) != 0) {
      ::_exit(127);
    }
    ::execv(argv.program(), argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  std::string error;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) != 0;) {
    if (n > 0) error.append(buffer, static_cast<std::size_t>(n));
    if (n < 0 && errno != EINTR) break;
  }
  ::close(pipe_fds[0]);
  std::ofstream(std::filesystem::path(work) / "stderr", std::ios::binary) << error;
  return WaitCli(pid);
}

// Every file under `root` (none when it does not exist): relative path -> bytes.
inline std::map<std::string, std::string> FilesUnder(const std::filesystem::path& root) {
  std::map<std::string, std::string> files;
  if (!std::filesystem::exists(root)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) files[std::filesystem::relative(entry.path(), root).string()] = ReadFile(entry.path());
  }
  return files;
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

// Whether OpenFOAM's interFoam and its etc/ are installed (the cfd tests skip without them).
inline bool OpenFoamInstalled() {
  return std::system("command -v interFoam > /dev/null 2>&1 && test -f /usr/share/openfoam/etc/controlDict") == 0;
}

// The lines of a text, without their newlines.
inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A JSON text (one key per line, as the program writes it) without the lines of the named keys.
inline std::string WithoutKeys(const std::string& json, const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& line : Lines(json)) {
    bool drop = false;
    for (const std::string& key : keys) drop = drop || line.find("\"" + key + "\":") != std::string::npos;
    if (!drop) out += line + "\n";
  }
  return out;
}

// The rows of a CSV text (its header first) without the named columns, each row's remaining
// cells joined with a comma after each.
inline std::vector<std::string> RowsWithoutColumns(const std::string& csv, const std::vector<std::string>& names) {
  std::vector<std::string> rows;
  std::vector<bool> keep;
  for (const std::string& line : Lines(csv)) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (keep.empty()) {
      for (const std::string& c : cells) keep.push_back(std::find(names.begin(), names.end(), c) == names.end());
    }
    std::string row;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i >= keep.size() || keep[i]) row += cells[i] + ",";
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace sloshdock::testing
