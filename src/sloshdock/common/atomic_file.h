// Atomic file output: long jobs write results through these so that a killed job never leaves
// a half-written file (the data goes to a temporary file in the same folder, then rename()).
#pragma once

#include <string>

namespace sloshdock {

// Writes `contents` to `path` atomically. Throws InputError naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// Creates a directory and its parents. Throws InputError naming the path on failure.
void CreateDirectories(const std::string& path);

}  // namespace sloshdock
