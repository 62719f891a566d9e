#include "sloshdock/eval/data_paths.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "sloshdock/common/error.h"

namespace sloshdock::embedded {
extern const char* const kDefaultMpcDockingYaml;
}  // namespace sloshdock::embedded

namespace sloshdock::eval {

namespace fs = std::filesystem;

const char* BuiltInMpcDockingYaml() { return embedded::kDefaultMpcDockingYaml; }

namespace {
// The running program's folder ("" when /proc/self/exe cannot be read).
fs::path ProgramDirectory() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : exe.parent_path();
}
}  // namespace

std::string ShippedDataDirectory() {
  if (const char* env = std::getenv("SLOSHDOCK_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!fs::is_directory(fs::path(env) / "models")) {
      throw InputError(std::string("SLOSHDOCK_DATA_DIR = '") + env + "' has no models/ folder");
    }
    return env;
  }
  std::vector<fs::path> candidates;
  const fs::path program = ProgramDirectory();
  if (!program.empty()) {
    candidates.push_back(program / ".." / "..");
    candidates.push_back(program / ".." / "share" / "sloshdock");
  }
  candidates.push_back(fs::current_path());
  std::string looked;
  for (const fs::path& candidate : candidates) {
    if (fs::is_directory(candidate / "models")) return fs::weakly_canonical(candidate).string();
    looked += (looked.empty() ? "" : ", ") + candidate.lexically_normal().string();
  }
  throw InputError("cannot find the shipped models/ folder (looked in " + looked +
                   "); set SLOSHDOCK_DATA_DIR to the sloshdock source folder");
}

}  // namespace sloshdock::eval
