#include "sloshdock/cfd/openfoam_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock::cfd {

namespace fs = std::filesystem;

namespace {

constexpr const char* kDataDir = "/usr/share/openfoam";

// The program's path: $SLOSHDOCK_OPENFOAM_BIN/<name>, else the first on PATH, else /usr/bin.
std::string FindProgram(const std::string& name) {
  if (const char* dir = std::getenv("SLOSHDOCK_OPENFOAM_BIN")) {
    const fs::path p = fs::path(dir) / name;
    return fs::exists(p) ? p.string() : std::string();
  }
  if (const char* path = std::getenv("PATH")) {
    std::stringstream dirs(path);
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
      const fs::path p = fs::path(dir) / name;
      if (!dir.empty() && access(p.c_str(), X_OK) == 0) return p.string();
    }
  }
  const fs::path p = fs::path("/usr/bin") / name;
  return access(p.c_str(), X_OK) == 0 ? p.string() : std::string();
}

}  // namespace

const char* OpenFoamInstallHint() {
  return "OpenFOAM is not installed: run `bash scripts/setup --with-cfd` (Debian package "
         "openfoam, about 500 MB)";
}

bool OpenFoamAvailable() {
  for (const char* name : {"interFoam", "blockMesh", "snappyHexMesh", "postProcess"}) {
    if (FindProgram(name).empty()) return false;
  }
  const char* data = std::getenv("WM_PROJECT_DIR");
  return fs::exists(fs::path(data != nullptr ? data : kDataDir) / "etc" / "controlDict");
}

void RequireOpenFoam() {
  if (!OpenFoamAvailable()) throw InputError(OpenFoamInstallHint());
}

std::string LastLogLines(const std::string& path, int count) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    lines.push_back(line.substr(first));
  }
  std::string out;
  const int start = std::max(0, static_cast<int>(lines.size()) - count);
  for (int i = start; i < static_cast<int>(lines.size()); ++i) {
    if (!out.empty()) out += " | ";
    out += lines[i];
  }
  return out.empty() ? "(empty log)" : out;
}

void RunOpenFoam(const std::string& program, const std::vector<std::string>& args,
                 const std::string& case_dir, const std::string& log_path, const std::string& what,
                 const SolverProgress& progress) {
  const std::string path = FindProgram(program);
  if (path.empty()) throw InputError(std::string(OpenFoamInstallHint()) + " (no " + program + ")");

  // Child: its own working directory, the log as stdout and stderr, OpenFOAM's data folder.
  const std::string log_file = fs::absolute(log_path).string();
  const std::string work_dir = fs::absolute(case_dir).string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw InputError(what + ": cannot start " + program + ": " + std::strerror(errno));
  if (pid == 0) {
    // The solver dies with sloshdock (killed, even by SIGKILL): a solver left running would go
    // on writing into the case that a resumed replay restarts from.
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(126);
    if (chdir(work_dir.c_str()) != 0) _exit(126);
    const int fd = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) _exit(126);
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
    if (std::getenv("WM_PROJECT_DIR") == nullptr) setenv("WM_PROJECT_DIR", kDataDir, 1);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(path.c_str()));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(path.c_str(), argv.data());
    _exit(127);
  }

  // Parent: wait, reading the log's newest "Time = " line for the progress.
  int status = 0;
  std::streamoff read_upto = 0;
  std::string pending;
  for (;;) {
    const pid_t done = waitpid(pid, &status, progress ? WNOHANG : 0);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) break;
    if (!progress) continue;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    std::ifstream log(log_path);
    log.seekg(read_upto);
    std::string chunk((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    read_upto += static_cast<std::streamoff>(chunk.size());
    pending += chunk;
    double latest = -1.0;
    std::size_t line_start = 0;
    for (std::size_t end; (end = pending.find('\n', line_start)) != std::string::npos; line_start = end + 1) {
      if (pending.compare(line_start, 7, "Time = ") == 0) latest = std::atof(pending.c_str() + line_start + 7);
    }
    pending.erase(0, line_start);
    if (latest >= 0.0) progress(latest);
  }

  // Failure: the exit status, or a fatal error that OpenFOAM reported and still exited 0 on.
  const std::string log_text = fs::exists(log_path) ? ReadTextFile(log_path, "log") : std::string();
  // (The banner's "Floating point exception trapping enabled" is not an error: a trapped
  // exception kills the program with SIGFPE, which the status shows.)
  const bool fatal = log_text.find("FOAM FATAL") != std::string::npos;
  std::string reason;
  if (WIFSIGNALED(status)) {
    reason = std::string("killed by signal ") + strsignal(WTERMSIG(status));
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    reason = "exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  } else if (fatal) {
    reason = "fatal error in its log";
  }
  if (!reason.empty()) {
    throw InputError(what + " failed (" + program + ", " + reason + "); last lines of " + log_path +
                     ": " + LastLogLines(log_path, 4));
  }
}

}  // namespace sloshdock::cfd
