#pragma once
// The exception family of the framework. The command maps each to its exit status.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace e2coop {

/// User text as a one-line message quotes it: control characters escaped as \xNN, and a text over
/// kMaxQuotedInput bytes cut to its first kQuotedInputHead bytes plus "... (N bytes)".
constexpr std::size_t kMaxQuotedInput = 200;
constexpr std::size_t kQuotedInputHead = 80;
std::string quoteInput(const std::string& text);

/// The largest input file (scenario, planner configuration, benchmark file) a loader reads.
constexpr std::size_t kMaxInputFileBytes = std::size_t(16) << 20;

/// The text of a user's input file. Throws InputError(path, "(file)", ...) when it cannot be read,
/// is not a regular file (a FIFO, a device, a directory: checked before opening, so nothing
/// blocks) or is larger than kMaxInputFileBytes (at most that plus one byte is read).
std::string readInputFile(const std::string& path);

/// Bad user input (exit status 2): names the file, the key and what was expected.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& key, const std::string& expected);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

/// A plugin module that could not be loaded (exit status 3).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A planner that failed inside a step (contained by the simulator or the benchmark).
class PlannerFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace e2coop
