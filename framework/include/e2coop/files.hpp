#pragma once
// Output files written so that an interrupted or failing run never leaves a half-written file: to a
// temporary name in the same directory, then renamed over the target; and the lock that keeps two
// commands out of one output directory.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace e2coop {

/// A file that could not be written (disk full, permissions, a vanished directory): what() names
/// the file and why.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A file written piece by piece under a temporary name next to `path` (".NAME.tmp.XXXXXX",
/// created with O_EXCL|O_NOFOLLOW), which appears under `path` only when committed
/// (commitTogether); destroyed uncommitted, it leaves nothing behind. For outputs too large to
/// hold in memory (a long flight's trajectory). Errors throw OutputError naming `path`.
class StagedFile {
 public:
  explicit StagedFile(std::string path);
  ~StagedFile();
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  /// Appends `data` (buffered; written out in blocks of about 1 MiB).
  void append(std::string_view data);
  const std::string& path() const { return path_; }

 private:
  friend void commitTogether(const std::vector<StagedFile*>& files);
  void flush();
  void writeOut(std::string_view data);
  /// Flushes, syncs and closes the temporary (before the rename).
  void finish();

  std::string path_, temporary_, buffer_;
  int fd_ = -1;
};

/// Renames every staged file over its target so that they appear together or not at all: each is
/// flushed and synced first, then each is renamed, then the directories are synced; when anything
/// fails, every temporary and every file renamed so far is removed, and OutputError names the file
/// and why.
void commitTogether(const std::vector<StagedFile*>& files);

/// Writes `content` to `path` atomically: to a new file with an unpredictable name in the
/// target's directory (".NAME.tmp.XXXXXX", created with O_EXCL|O_NOFOLLOW, so a planted file or
/// symlink is never written through), synced, renamed over `path`, then the directory synced. On
/// any failure the temporary is removed and OutputError names `path` and why.
void writeFileAtomically(const std::string& path, const std::string& content);

/// Writes every (path, content) so that they appear together or not at all (commitTogether of
/// StagedFiles holding the contents).
void writeFilesTogether(const std::vector<std::pair<std::string, std::string>>& files);

/// The whole file as text (an empty file is ""). Throws std::runtime_error naming the file when it
/// cannot be read.
std::string readFile(const std::string& path);

/// Whether `name` (a file name, no directory) is one of this project's temporaries:
/// ".NAME.tmp.XXXXXX" with 6 to 12 letters or digits after the last ".tmp.".
bool isTemporaryName(const std::string& name);
/// Removes what an interrupted writer left in `dir`: every entry with a temporary's name
/// (isTemporaryName). Safe only while holding the directory's exclusive DirectoryLock (nobody
/// else is writing there).
void removeTemporaries(const std::string& dir);

/// `s` as one word for the POSIX shell: in single quotes, each ' written as '\''.
std::string shellQuote(const std::string& s);

/// FNV-1a, 64 bits, of `data`, continuing from `hash`.
std::uint64_t fnv1a64(std::string_view data, std::uint64_t hash = 0xcbf29ce484222325ULL);
/// 16 lowercase hexadecimal digits.
std::string hex64(std::uint64_t value);

/// A lock on an output directory for a whole run: flock(LOCK_NB) on DIR/.lock, held by this
/// process only (O_CLOEXEC, and closed in the children the exec layer forks). Creates DIR when
/// missing. Without `part` the lock is exclusive: nobody else uses DIR. With `part` (a shard,
/// "shard-K-of-N") the lock on DIR/.lock is shared, so shards that share DIR run together, and
/// DIR/.lock.PART is held exclusively, so the same part does not run twice; an exclusive holder
/// (a merge, an unsharded run) and shared ones exclude each other. Throws InputError("COMMAND",
/// "--out DIR", ...): DIR cannot be created or is not a directory, or another e2coop command
/// (bench, campaign, run --out) is using it.
/// "shard-K-of-N": what a shard's lock part (DirectoryLock) and a campaign shard's journal are named.
std::string shardName(int k, int n);

class DirectoryLock {
 public:
  DirectoryLock(const std::string& dir, const std::string& command, const std::string& part = "");
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1, part_fd_ = -1;
};

/// Creates `dir` (and its parents) for output; throws InputError("COMMAND", "--out DIR",
/// "cannot create directory DIR: why") when it cannot or when DIR is not a directory.
void createOutputDirectory(const std::string& dir, const std::string& command);

}  // namespace e2coop
