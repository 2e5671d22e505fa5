#pragma once
// Running a piece of work in a forked child process, so that a planner module that crashes (a
// segmentation fault, an abort) or never returns cannot take its caller down with it. The child
// writes its result to a pipe; the caller gets what was written and how the child ended.
//
// Stopping: once `stop()` turns true the child is asked to stop (SIGUSR1: childStopRequested()
// turns true in the child, which its work polls) and gets `grace_s` seconds to finish before it is
// killed. POSIX only.
//
// The child has only the calling thread. With glibc's allocator that is safe whatever the other
// threads do; with GCC 12's AddressSanitizer runtime a child forked while another thread
// allocates can deadlock (it then ends as Killed), so sanitizer builds of `e2coop bench`, where
// OMPL runs threads during solve(), fly in process.

#include <functional>
#include <string>
#include <string_view>

namespace e2coop {

struct ChildOutcome {
  enum class Kind {
    Exited,     ///< returned or exited; `code` is the exit status
    Signalled,  ///< died of a signal of its own (a crash); `code` is the signal
    Killed,     ///< still running `grace_s` after the stop request, killed
  };
  Kind kind = Kind::Exited;
  int code = 0;
  std::string output;  ///< everything the child wrote to its pipe

  bool ok() const { return kind == Kind::Exited && code == 0; }
  /// One line for a message: "exit status 3", "signal 11 (Segmentation fault)",
  /// "still running 2 s after it was asked to stop".
  std::string describe() const;
};

/// Forks; the child runs `work(fd)` (fd: the pipe's write end) and exits with its return value (1
/// after printing the message of an exception it let out). The parent collects the output, calling
/// `on_output` with each chunk as it arrives, polls `stop` every few milliseconds, and returns when
/// the child has ended. Throws std::runtime_error when the child cannot be started.
ChildOutcome runInChild(const std::function<int(int fd)>& work, const std::function<bool()>& stop,
                        double grace_s,
                        const std::function<void(std::string_view)>& on_output = {});

/// In a child of runInChild: true once the parent asked it to stop.
bool childStopRequested();

/// Writes all of `data` to `fd` (retrying on partial writes and EINTR); false on error.
bool writeAll(int fd, std::string_view data);

}  // namespace e2coop
