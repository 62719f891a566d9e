#include "sloshdock/common/file_io.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sloshdock/common/error.h"

namespace sloshdock {

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write output file '" + temporary + "'");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) throw InputError("writing output file '" + temporary + "' failed (disk full?)");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw InputError("cannot move '" + temporary + "' to output file '" + path + "'");
  }
}

std::string ReadTextFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what + " '" + path + "' cannot be opened (missing or unreadable)");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void CreateDirectories(const std::string& path) {
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) throw InputError("cannot create output folder '" + path + "': " + error.message());
}

}  // namespace sloshdock
