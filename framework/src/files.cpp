#include "e2coop/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <stdexcept>
#include <utility>

#include "e2coop/errors.hpp"
#include "e2coop/exec/process_pool.hpp"

namespace e2coop {
namespace fs = std::filesystem;

namespace {

std::string why() { return std::strerror(errno); }

std::string directoryOf(const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

/// 12 unpredictable characters for a temporary name.
std::string randomSuffix() {
  static const char kAlphabet[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  unsigned char bytes[12];
  if (::getrandom(bytes, sizeof bytes, 0) != ssize_t(sizeof bytes)) {
    std::random_device device;
    for (auto& b : bytes) b = static_cast<unsigned char>(device());
  }
  std::string s;
  for (unsigned char b : bytes) s += kAlphabet[b % (sizeof kAlphabet - 1)];
  return s;
}

/// fsync of a directory, so that a rename in it survives a crash. Filesystems that cannot sync a
/// directory (EINVAL) are let be.
void syncDirectory(const std::string& dir, const std::string& path) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw OutputError("cannot write " + path + ": cannot open " + dir + ": " + why());
  const int rc = ::fsync(fd);
  const std::string reason = rc != 0 ? why() : "";
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL && err != EROFS)
    throw OutputError("cannot write " + path + ": cannot sync " + dir + ": " + reason);
}

}  // namespace

StagedFile::StagedFile(std::string path) : path_(std::move(path)) {
  const std::string stem = (fs::path(directoryOf(path_)) /
                            ("." + fs::path(path_).filename().string() + ".tmp."))
                               .string();
  for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
    temporary_ = stem + randomSuffix();
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0 && errno != EEXIST) break;
  }
  if (fd_ < 0) throw OutputError("cannot write " + path_ + ": " + why());
}

StagedFile::~StagedFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
}

void StagedFile::append(std::string_view data) {
  constexpr std::size_t kBlock = std::size_t(1) << 20;
  if (fd_ < 0) throw OutputError("cannot write " + path_ + ": already committed");
  if (buffer_.size() + data.size() < kBlock) {
    buffer_.append(data);
    return;
  }
  flush();
  writeOut(data);  // a large piece goes out as it is, not through the buffer
}

void StagedFile::flush() {
  writeOut(buffer_);
  buffer_.clear();
}

void StagedFile::writeOut(std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd_, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError("cannot write " + path_ + ": " + (n < 0 ? why() : "short write"));
    data.remove_prefix(std::size_t(n));
  }
}

void StagedFile::finish() {
  flush();
  if (::fsync(fd_) != 0) throw OutputError("cannot write " + path_ + ": " + why());
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw OutputError("cannot write " + path_ + ": " + why());
}

void commitTogether(const std::vector<StagedFile*>& files) {
  std::vector<std::string> renamed;
  try {
    for (StagedFile* f : files) f->finish();
    for (StagedFile* f : files) {
      if (std::rename(f->temporary_.c_str(), f->path_.c_str()) != 0)
        throw OutputError("cannot write " + f->path_ + ": cannot rename " + f->temporary_ + ": " +
                          why());
      f->temporary_.clear();
      renamed.push_back(f->path_);
    }
    std::vector<std::string> synced;
    for (StagedFile* f : files) {
      const std::string dir = directoryOf(f->path_);
      if (std::find(synced.begin(), synced.end(), dir) != synced.end()) continue;
      syncDirectory(dir, f->path_);
      synced.push_back(dir);
    }
  } catch (...) {
    // The temporaries go with their StagedFiles; what was renamed already goes now.
    for (const auto& r : renamed) ::unlink(r.c_str());
    throw;
  }
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  writeFilesTogether({{path, content}});
}

void writeFilesTogether(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::unique_ptr<StagedFile>> staged;
  std::vector<StagedFile*> all;
  for (const auto& [path, content] : files) {
    staged.push_back(std::make_unique<StagedFile>(path));
    staged.back()->append(content);
    all.push_back(staged.back().get());
  }
  commitTogether(all);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path + ": " + why());
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) text.append(buf, std::size_t(in.gcount()));
  if (in.bad()) throw std::runtime_error("cannot read " + path + ": " + why());
  return text;
}

bool isTemporaryName(const std::string& name) {
  const std::size_t at = name.rfind(".tmp.");
  if (name.empty() || name[0] != '.' || at == std::string::npos) return false;
  const std::string suffix = name.substr(at + 5);  // mkdtemp's 6 characters or randomSuffix's 12
  return suffix.size() >= 6 && suffix.size() <= 12 &&
         std::all_of(suffix.begin(), suffix.end(),
                     [](unsigned char c) { return std::isalnum(c) != 0; });
}

void removeTemporaries(const std::string& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (isTemporaryName(entry.path().filename().string())) fs::remove_all(entry.path(), ec);
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::uint64_t fnv1a64(std::string_view data, std::uint64_t hash) {
  for (unsigned char c : data) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::string hex64(std::uint64_t value) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
  return buf;
}

void createOutputDirectory(const std::string& dir, const std::string& command) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(dir, ec)) && !fs::is_directory(dir, ec)) {
    ec = std::make_error_code(std::errc::not_a_directory);
  } else {
    fs::create_directories(dir, ec);
    if (!ec && !fs::is_directory(dir, ec)) ec = std::make_error_code(std::errc::not_a_directory);
  }
  if (ec)
    throw InputError(command, "--out " + dir, "cannot create directory " + dir + ": " + ec.message());
  // Writable? (A read-only filesystem, or permissions, would only show after the work.)
  const std::string probe = (fs::path(dir) / (".e2coop-probe.tmp." + randomSuffix())).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(command, "--out " + dir, "cannot write in directory " + dir + ": " + why());
  ::close(fd);
  ::unlink(probe.c_str());
}

namespace {

/// Opens and flocks PATH (LOCK_EX or LOCK_SH, never waiting); the descriptor, or throws
/// InputError naming DIR, with `busy` as the reason when someone else holds it.
int lockFile(const std::string& path, int how, const std::string& command, const std::string& dir,
             const std::string& busy) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(command, "--out " + dir, "cannot lock the directory (" + path + "): " + why());
  if (::flock(fd, how | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    throw InputError(command, "--out " + dir,
                     err == EWOULDBLOCK
                         ? busy + " (it holds " + path + "); wait for it to finish or use another --out"
                         : "cannot lock the directory (" + path + "): " + std::strerror(err));
  }
  exec::closeInChildren(fd);
  return fd;
}

}  // namespace

std::string shardName(int k, int n) {
  return "shard-" + std::to_string(k) + "-of-" + std::to_string(n);
}

DirectoryLock::DirectoryLock(const std::string& dir, const std::string& command,
                             const std::string& part) {
  createOutputDirectory(dir, command);
  const std::string path = (fs::path(dir) / ".lock").string();
  fd_ = lockFile(path, part.empty() ? LOCK_EX : LOCK_SH, command, dir,
                 part.empty() ? "another e2coop command is using this directory"
                              : "another e2coop command (not a shard) is using this directory");
  if (part.empty()) return;
  try {
    part_fd_ = lockFile(path + "." + part, LOCK_EX, command, dir,
                        "another e2coop command is running " + part + " in this directory");
  } catch (...) {
    exec::keepInChildren(fd_);
    ::close(fd_);
    throw;
  }
}

DirectoryLock::~DirectoryLock() {
  for (const int fd : {part_fd_, fd_}) {
    if (fd < 0) continue;
    exec::keepInChildren(fd);
    ::close(fd);
  }
}

}  // namespace e2coop
