#pragma once
// Output files written so that an interrupted or failing run never leaves a half-written file: to a
// temporary name in the same directory, then renamed over the target.

#include <string>

namespace e2coop {

/// Writes `content` to `path` atomically. Throws std::runtime_error naming the file.
void writeFileAtomically(const std::string& path, const std::string& content);

/// The whole file as text. Throws std::runtime_error naming the file when it cannot be read.
std::string readFile(const std::string& path);

}  // namespace e2coop
