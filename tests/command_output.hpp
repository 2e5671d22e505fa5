#pragma once
// What a shell command printed on standard output, for the tests that run the `e2coop` command.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace e2coop::testing_support {

/// Runs `command` through the shell; its standard output, and (when `status` is given) its exit
/// status (-1 when it did not exit normally).
inline std::string capture(const std::string& command, int* status = nullptr) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  char buf[4096];
  while (pipe && std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int raw = pipe ? ::pclose(pipe) : -1;
  if (status) *status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return out;
}

}  // namespace e2coop::testing_support
