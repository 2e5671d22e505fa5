#include "e2coop/errors.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <utility>

namespace e2coop {

namespace {

// The expected part of a message holds quoted input already cut by quoteInput; this bounds what
// is left (a list of valid keys, a parser's message) so that no message is more than a few lines.
constexpr std::size_t kMaxExpectedPart = 2000;

// Control characters as \xNN: the command prints what() as one line (and scripts grep it), and
// echoed input must not move the terminal's cursor or change its colours.
std::string escapeControls(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

// The first `head` bytes of `text` (not splitting a UTF-8 sequence), "... (N bytes)" when cut.
std::string cut(const std::string& text, std::size_t max, std::size_t head) {
  if (text.size() <= max) return text;
  std::size_t n = head;
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  return text.substr(0, n) + "... (" + std::to_string(text.size()) + " bytes)";
}

// A part of the message: line breaks (a parser's message, a file name) read as spaces, the other
// control characters escaped, at most `max` bytes.
std::string part(std::string text, std::size_t max, std::size_t head) {
  std::replace_if(
      text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return escapeControls(cut(text, max, head));
}

// An error about the file as a whole has no key; "(file)" keeps the three-part form.
std::string keyOrFile(const std::string& key) {
  return key.empty() ? std::string("(file)") : key;
}

std::string sizeText(std::size_t bytes) {
  return std::to_string(bytes >> 20) + " MiB";
}

}  // namespace

std::string quoteInput(const std::string& text) {
  return escapeControls(cut(text, kMaxQuotedInput, kQuotedInputHead));
}

InputError::InputError(const std::string& file, const std::string& key,
                       const std::string& expected)
    : std::runtime_error(part(file, kMaxQuotedInput, kQuotedInputHead) + ": " +
                         part(keyOrFile(key), kMaxQuotedInput, kQuotedInputHead) + ": " +
                         part(expected, kMaxExpectedPart, kMaxExpectedPart)),
      file_(part(file, kMaxQuotedInput, kQuotedInputHead)),
      key_(part(keyOrFile(key), kMaxQuotedInput, kQuotedInputHead)) {}

std::string readInputFile(const std::string& path) {
  const auto unreadable = [&](int error) {
    return InputError(path, "(file)", std::string("cannot be read (") + std::strerror(error) + ")");
  };
  const auto kindOf = [](mode_t mode) -> std::string {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
    if (S_ISSOCK(mode)) return "a socket";
    return "something else";
  };
  const auto notRegular = [&](mode_t mode) {
    return InputError(path, "(file)", "expected a regular file, got " + kindOf(mode));
  };
  const auto tooLarge = [&](const std::string& got) {
    return InputError(path, "(file)",
                      "expected at most " + sizeText(kMaxInputFileBytes) + ", got " + got);
  };
  // stat before open: opening a FIFO blocks until a writer comes, a device may never end.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw unreadable(errno);
  if (!S_ISREG(st.st_mode)) throw notRegular(st.st_mode);
  if (static_cast<unsigned long long>(st.st_size) > kMaxInputFileBytes)
    throw tooLarge(std::to_string(st.st_size) + " bytes");
  // O_NONBLOCK: the path may have been replaced by a FIFO since; fstat checks what was opened.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw unreadable(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0) throw unreadable(errno);
  if (!S_ISREG(st.st_mode)) throw notRegular(st.st_mode);
  // At most the cap plus one byte: a file that grows while it is read is still bounded.
  std::string text;
  char buf[65536];
  while (text.size() <= kMaxInputFileBytes) {
    const std::size_t want = std::min(sizeof buf, kMaxInputFileBytes + 1 - text.size());
    const ssize_t got = ::read(fd, buf, want);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw unreadable(errno);
    }
    if (got == 0) break;
    text.append(buf, static_cast<std::size_t>(got));
  }
  if (text.size() > kMaxInputFileBytes) throw tooLarge("more than that");
  return text;
}

}  // namespace e2coop
