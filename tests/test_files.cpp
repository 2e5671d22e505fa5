// Output files (files.hpp), issue 15.3: the temporary of an atomic write cannot be hijacked by a
// planted file or symlink, the content is right, and a failing write (a full disk: a file size
// limit in a child) leaves no temporary behind and names the file; files written together appear
// together or not at all; the output directory's lock is held by this process only.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "e2coop/errors.hpp"
#include "e2coop/exec/process_pool.hpp"
#include "e2coop/files.hpp"

namespace e2coop {
namespace {
namespace fs = std::filesystem;

std::string temp(const std::string& name) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("e2coop_files_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::size_t entries(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename() != "victim" ? 1 : 0;
  return n;
}

TEST(WriteFileAtomically, APlantedSymlinkIsNeverWrittenThrough) {
  const std::string dir = temp("symlink");
  const std::string victim = dir + "/victim", target = dir + "/out.txt";
  std::ofstream(victim) << "precious";
  // The names a writer could be tricked into: the old predictable one and temporaries' shapes.
  for (const std::string& planted :
       {target + ".tmp." + std::to_string(::getpid()), dir + "/.out.txt.tmp.XXXXXX",
        dir + "/.out.txt.tmp.", target + ".tmp"})
    fs::create_symlink(victim, planted);
  writeFileAtomically(target, "fresh content\n");
  EXPECT_EQ(readFile(victim), "precious");
  EXPECT_EQ(readFile(target), "fresh content\n");
  EXPECT_FALSE(fs::is_symlink(target));
  // The target itself a symlink: replaced, not written through.
  const std::string link = dir + "/link.txt";
  fs::create_symlink(victim, link);
  writeFileAtomically(link, "x");
  EXPECT_EQ(readFile(victim), "precious");
  EXPECT_FALSE(fs::is_symlink(link));
  EXPECT_EQ(readFile(link), "x");
  // Nothing else was created: the target, the link and the planted four.
  EXPECT_EQ(entries(dir), 6u);
}

TEST(WriteFileAtomically, WritesEmptyAndLargeContentExactly) {
  const std::string dir = temp("content");
  writeFileAtomically(dir + "/empty", "");
  EXPECT_EQ(readFile(dir + "/empty"), "");
  std::string big(3 << 20, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = char(i * 7919 % 251);
  writeFileAtomically(dir + "/big", big);
  EXPECT_EQ(readFile(dir + "/big"), big);
  writeFileAtomically(dir + "/big", "replaced");
  EXPECT_EQ(readFile(dir + "/big"), "replaced");
  EXPECT_EQ(entries(dir), 2u);
}

/// Runs `body` in a forked child whose files may not grow beyond `limit` bytes (the write fails
/// with EFBIG as on a full disk); the child's exit status.
int withFileSizeLimit(rlim_t limit, const std::function<int()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit r{limit, limit};
    ::setrlimit(RLIMIT_FSIZE, &r);
    int status = 99;
    try {
      status = body();
    } catch (...) {
      status = 98;
    }
    ::_exit(status);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Whether `write`, run with files limited to `limit` bytes, fails with an error that names
/// `name`: 0 when it does, 1 when the error names something else, 2 when it does not fail.
int failsNaming(rlim_t limit, const std::string& name, const std::function<void()>& write) {
  return withFileSizeLimit(limit, [&] {
    try {
      write();
    } catch (const std::runtime_error& e) {  // OutputError is one
      return std::string(e.what()).find(name) != std::string::npos ? 0 : 1;
    }
    return 2;
  });
}

TEST(WriteFileAtomically, AFullDiskLeavesNoTemporaryAndNamesTheFile) {
  const std::string dir = temp("full");
  const std::string target = dir + "/metrics.json";
  EXPECT_EQ(failsNaming(100, target, [&] {
    writeFileAtomically(target, std::string(1000, 'x'));
  }), 0);
  EXPECT_EQ(entries(dir), 0u);
  // A directory that is a file: nothing is written, the message names the file.
  const std::string file = dir + "/plain";
  std::ofstream(file) << "a file";
  try {
    writeFileAtomically(file + "/x.csv", "x");
    ADD_FAILURE() << "wrote below a regular file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file + "/x.csv"), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(dir), 1u);
}

TEST(WriteFilesTogether, AllOrNothing) {
  const std::string dir = temp("together");
  const std::vector<std::pair<std::string, std::string>> files = {
      {dir + "/a.csv", "small"}, {dir + "/b.csv", std::string(1000, 'y')}, {dir + "/c.json", "{}"}};
  EXPECT_EQ(failsNaming(100, "b.csv", [&] {
    writeFilesTogether(files);
  }), 0);
  EXPECT_EQ(entries(dir), 0u);
  writeFilesTogether(files);
  EXPECT_EQ(entries(dir), 3u);
  EXPECT_EQ(readFile(dir + "/b.csv"), files[1].second);
}

TEST(StagedFile, AppearsOnlyWhenCommittedWithEveryPieceInOrder) {
  const std::string dir = temp("staged");
  std::string expected;
  {
    StagedFile a(dir + "/a.csv"), b(dir + "/b.csv");
    for (int k = 0; k < 200000; ++k) {  // many small pieces past the 1 MiB block
      const std::string row = std::to_string(k) + ",x\n";
      a.append(row);
      expected += row;
    }
    const std::string big(3 << 20, 'z');  // one piece larger than a block
    a.append(big);
    expected += big;
    b.append("");
    EXPECT_FALSE(fs::exists(dir + "/a.csv"));
    EXPECT_EQ(entries(dir), 2u);  // the two temporaries, hidden
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_TRUE(isTemporaryName(e.path().filename().string())) << e.path();
    commitTogether({&a, &b});
    EXPECT_THROW(a.append("late"), OutputError);
  }
  EXPECT_EQ(readFile(dir + "/a.csv"), expected);
  EXPECT_EQ(readFile(dir + "/b.csv"), "");
  EXPECT_EQ(entries(dir), 2u);
  {
    StagedFile c(dir + "/c.csv");
    c.append("never committed");
  }
  EXPECT_EQ(entries(dir), 2u);  // destroyed uncommitted: nothing behind
}

TEST(StagedFile, AFullDiskWhileAppendingOrCommittingLeavesNothingAndNamesTheFile) {
  const std::string dir = temp("staged_full");
  // While appending: a block written out fails (EFBIG as on a full disk).
  EXPECT_EQ(failsNaming(4096, dir + "/trajectory.csv", [&] {
    StagedFile f(dir + "/trajectory.csv");
    for (int k = 0; k < 100000; ++k) f.append("0123456789abcdef\n");
  }), 0);
  EXPECT_EQ(entries(dir), 0u);
  // While committing: the second file's last bytes do not fit; neither file appears.
  EXPECT_EQ(failsNaming(4096, "b.csv", [&] {
    StagedFile a(dir + "/a.csv"), b(dir + "/b.csv");
    a.append("small");
    b.append(std::string(5000, 'y'));
    commitTogether({&a, &b});
  }), 0);
  EXPECT_EQ(entries(dir), 0u);
}

TEST(RemoveTemporaries, RemovesOnlyThisProjectsTemporaries) {
  const std::string dir = temp("temporaries");
  for (const char* name :
       {".trajectory.csv.tmp.AbC123xyz789", ".results.db.tmp.Xy12ab", ".local_x.log.tmp.abcdef"})
    std::ofstream(dir + "/" + std::string(name)) << "left by an interrupted run";
  const std::vector<std::string> kept = {"notes.tmp.txt", "trajectory.csv", ".hidden.tmp.",
                                         ".a.tmp.has-dash", "data.tmp.abcdef", ".x.tmp.abc"};
  for (const std::string& name : kept) std::ofstream(dir + "/" + name) << "the user's";
  removeTemporaries(dir);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  std::vector<std::string> want = kept;
  std::sort(want.begin(), want.end());
  EXPECT_EQ(left, want);
}

TEST(ReadFile, AnEmptyFileIsEmptyAndAMissingOneIsNamed) {
  const std::string dir = temp("read");
  std::ofstream(dir + "/empty").close();
  EXPECT_EQ(readFile(dir + "/empty"), "");
  try {
    readFile(dir + "/missing");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/missing"), std::string::npos);
  }
}

TEST(Fnv1a64, KnownValues) {
  EXPECT_EQ(hex64(fnv1a64("")), "cbf29ce484222325");
  EXPECT_EQ(hex64(fnv1a64("a")), "af63dc4c8601ec8c");
  EXPECT_EQ(fnv1a64("bar", fnv1a64("foo")), fnv1a64("foobar"));
}

// Issue 15.2: the lock is exclusive, names the directory, and no forked worker holds it.
TEST(DirectoryLock, IsExclusiveAndNotHeldByWorkers) {
  const std::string dir = temp("lock") + "/out";
  {
    const DirectoryLock lock(dir, "bench");
    try {
      const DirectoryLock second(dir, "campaign");
      ADD_FAILURE() << "locked twice";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(dir), std::string::npos) << what;
      EXPECT_NE(what.find("another e2coop command is using"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos);
    }
    // A worker has no descriptor of DIR/.lock open (it closed the one it was forked with).
    const std::string lock_path = fs::canonical(dir + "/.lock").string();
    const exec::Outcome o = exec::runIsolated(
        [&](exec::Channel& channel) {
          for (const auto& e : fs::directory_iterator("/proc/self/fd")) {
            std::error_code ec;
            if (fs::read_symlink(e.path(), ec).string() == lock_path) return 1;
          }
          channel.end();
          return 0;
        },
        10.0, [] { return false; }, 2.0);
    EXPECT_TRUE(o.ok()) << o.describe();
  }
  const DirectoryLock again(dir, "bench");  // free once released
}

TEST(DirectoryLock, AnOutputThatIsAFileIsBadOutput) {
  const std::string dir = temp("lock_file");
  std::ofstream(dir + "/plain") << "x";
  try {
    const DirectoryLock lock(dir + "/plain", "bench");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create directory " + dir + "/plain: Not a directory"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace e2coop
