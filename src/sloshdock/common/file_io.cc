#include "sloshdock/common/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sloshdock/common/error.h"

namespace sloshdock {

namespace {

// The reason of the last failed call, with a hint for the two that a long job meets.
std::string Reason(int error) {
  std::string text = std::strerror(error);
  if (error == ENOSPC || error == EFBIG || error == EDQUOT) text += " (disk full or file size limit)";
  return text;
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw InputError("cannot write output file '" + path + "': " + Reason(errno));
  }
  // Every byte written, then closed: a short write, a failed write (EFBIG under a file size
  // limit, ENOSPC on a full disk) or a failed close removes the temporary file, and `path`
  // keeps what it held before.
  int error = 0;
  for (std::size_t done = 0; done < contents.size() && error == 0;) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno != EINTR) {
      error = errno;
    } else if (n == 0) {
      error = EIO;
    }
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    throw InputError("writing output file '" + path + "' failed: " + Reason(error));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    error = errno;
    ::unlink(temporary.c_str());
    throw InputError("cannot move '" + temporary + "' to output file '" + path + "': " + Reason(error));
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
