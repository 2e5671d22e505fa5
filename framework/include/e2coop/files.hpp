#pragma once
// Output files written so that an interrupted or failing run never leaves a half-written file: to a
// temporary name in the same directory, then renamed over the target; and the lock that keeps two
// commands out of one output directory.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace e2coop {

/// Writes `content` to `path` atomically: to a new file with an unpredictable name in the
/// target's directory (".NAME.tmp.XXXXXX", created with O_EXCL|O_NOFOLLOW, so a planted file or
/// symlink is never written through), synced, renamed over `path`, then the directory synced. On
/// any failure the temporary is removed and std::runtime_error names `path` and why.
void writeFileAtomically(const std::string& path, const std::string& content);

/// Writes every (path, content) so that they appear together or not at all: every temporary is
/// written and synced first, then each is renamed; when anything fails, every temporary and every
/// file renamed so far is removed, and std::runtime_error names the file and why.
void writeFilesTogether(const std::vector<std::pair<std::string, std::string>>& files);

/// The whole file as text (an empty file is ""). Throws std::runtime_error naming the file when it
/// cannot be read.
std::string readFile(const std::string& path);

/// Removes what an interrupted writer left in `dir`: every entry whose name holds ".tmp.". Safe
/// only while holding the directory's DirectoryLock (nobody else is writing there).
void removeTemporaries(const std::string& dir);

/// FNV-1a, 64 bits, of `data`, continuing from `hash`.
std::uint64_t fnv1a64(std::string_view data, std::uint64_t hash = 0xcbf29ce484222325ULL);
/// 16 lowercase hexadecimal digits.
std::string hex64(std::uint64_t value);

/// An exclusive lock on an output directory for a whole run: flock(LOCK_EX|LOCK_NB) on DIR/.lock,
/// held by this process only (O_CLOEXEC, and closed in the children the exec layer forks). Creates
/// DIR when missing. Throws InputError("COMMAND", "--out DIR", ...): DIR cannot be created or is
/// not a directory, or another e2coop bench or campaign is using it.
class DirectoryLock {
 public:
  DirectoryLock(const std::string& dir, const std::string& command);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

/// Creates `dir` (and its parents) for output; throws InputError("COMMAND", "--out DIR",
/// "cannot create directory DIR: why") when it cannot or when DIR is not a directory.
void createOutputDirectory(const std::string& dir, const std::string& command);

}  // namespace e2coop
