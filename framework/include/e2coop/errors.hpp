#pragma once
// The exception family of the framework. The command maps each to its exit status.

#include <stdexcept>
#include <string>

namespace e2coop {

/// Bad user input (exit status 2): names the file, the key and what was expected.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, const std::string& expected);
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
