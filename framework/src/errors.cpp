#include "e2coop/errors.hpp"

#include <algorithm>
#include <utility>

namespace e2coop {

namespace {

// The command prints what() as one line (and scripts grep it), so a part quoting user text or a
// parser message must not break it.
std::string oneLine(std::string text) {
  std::replace_if(
      text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return text;
}

// An error about the file as a whole has no key; "(file)" keeps the three-part form.
std::string keyOrFile(std::string key) {
  return key.empty() ? std::string("(file)") : key;
}

}  // namespace

InputError::InputError(std::string file, std::string key, const std::string& expected)
    : std::runtime_error(oneLine(file) + ": " + oneLine(keyOrFile(key)) + ": " + oneLine(expected)),
      file_(oneLine(std::move(file))),
      key_(oneLine(keyOrFile(std::move(key)))) {}

}  // namespace e2coop
