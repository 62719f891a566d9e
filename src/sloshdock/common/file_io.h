// File input and output. Long jobs write results through WriteFileAtomically so that a killed
// job never leaves a half-written file (the data goes to a temporary file in the same folder,
// then rename()).
#pragma once

#include <string>

namespace sloshdock {

// Writes `contents` to `path` atomically: into `path`.tmp, every write and the close checked,
// then renamed over `path`. Throws InputError naming the path and the reason on failure (a full
// disk, a file size limit); `path` then keeps what it held before and no temporary is left. No
// fsync: a killed process loses nothing that reached the kernel, a power cut may.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// Reads a whole text file. Throws InputError "<what> '<path>' cannot be opened (missing or
// unreadable)" when it cannot be read.
std::string ReadTextFile(const std::string& path, const std::string& what);

// Creates a directory and its parents. Throws InputError naming the path on failure.
void CreateDirectories(const std::string& path);

}  // namespace sloshdock
