#include "e2coop/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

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

/// Writes `content` to a new temporary file next to `path`, synced; returns its name. Throws
/// std::runtime_error naming `path`, with nothing left behind.
std::string writeTemporary(const std::string& path, const std::string& content) {
  const std::string stem =
      (fs::path(directoryOf(path)) / ("." + fs::path(path).filename().string() + ".tmp.")).string();
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = stem + randomSuffix();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) throw std::runtime_error("cannot write " + path + ": " + why());
  auto fail = [&](const std::string& reason) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + reason);
  };
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(n < 0 ? why() : "short write");
    data += n;
    left -= std::size_t(n);
  }
  if (::fsync(fd) != 0) fail(why());
  if (::close(fd) != 0) {
    const std::string reason = why();
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + reason);
  }
  return tmp;
}

/// fsync of a directory, so that a rename in it survives a crash. Filesystems that cannot sync a
/// directory (EINVAL) are let be.
void syncDirectory(const std::string& dir, const std::string& path) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot write " + path + ": cannot open " + dir + ": " + why());
  const int rc = ::fsync(fd);
  const std::string reason = rc != 0 ? why() : "";
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL && err != EROFS)
    throw std::runtime_error("cannot write " + path + ": cannot sync " + dir + ": " + reason);
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& content) {
  writeFilesTogether({{path, content}});
}

void writeFilesTogether(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temporaries, renamed;
  auto undo = [&] {
    for (const auto& t : temporaries) ::unlink(t.c_str());
    for (const auto& r : renamed) ::unlink(r.c_str());
  };
  try {
    for (const auto& [path, content] : files) temporaries.push_back(writeTemporary(path, content));
    for (std::size_t i = 0; i < files.size(); ++i) {
      const std::string& path = files[i].first;
      if (std::rename(temporaries[i].c_str(), path.c_str()) != 0)
        throw std::runtime_error("cannot write " + path + ": cannot rename " + temporaries[i] +
                                 ": " + why());
      temporaries[i].clear();
      renamed.push_back(path);
    }
    std::vector<std::string> synced;
    for (const auto& [path, content] : files) {
      const std::string dir = directoryOf(path);
      bool done = false;
      for (const auto& d : synced) done = done || d == dir;
      if (!done) syncDirectory(dir, path);
      synced.push_back(dir);
    }
  } catch (...) {
    undo();
    throw;
  }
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

void removeTemporaries(const std::string& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.path().filename().string().find(".tmp.") != std::string::npos)
      fs::remove_all(entry.path(), ec);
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

DirectoryLock::DirectoryLock(const std::string& dir, const std::string& command) {
  createOutputDirectory(dir, command);
  const std::string path = (fs::path(dir) / ".lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(command, "--out " + dir, "cannot lock the directory (" + path + "): " + why());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw InputError(command, "--out " + dir,
                     err == EWOULDBLOCK
                         ? "another e2coop bench or campaign is using this directory (it holds " +
                               path + "); wait for it to finish or use another --out"
                         : "cannot lock the directory (" + path + "): " + std::strerror(err));
  }
  exec::closeInChildren(fd_);
}

DirectoryLock::~DirectoryLock() {
  if (fd_ < 0) return;
  exec::keepInChildren(fd_);
  ::close(fd_);
}

}  // namespace e2coop
