// The command and the plugin manifests (issue 15 item 7): a library without a manifest on
// E2COOP_PLUGIN_PATH never runs, a broken module only fails the commands that need one of its
// types (exit 3, the dynamic loader's own message), directories writable by others are refused.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "e2coop/plugin.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kSource = E2COOP_SOURCE_DIR;
const std::string kBinary = std::string(E2COOP_BINARY_DIR) + "/bin/e2coop";
const std::string kDemo = kSource + "/benchmarks/scenarios/demo_single.yaml";
const std::string kMarkerFixture = std::string(E2COOP_BINARY_DIR) + "/tests/plugins/libfixture_marker.so";

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string freshDir(const std::string& stem) {
  std::string pattern = testing::TempDir() + "e2coop_manifests_" + stem + "_XXXXXX";
  const char* made = ::mkdtemp(pattern.data());
  if (!made) throw std::runtime_error("mkdtemp failed");
  return made;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

struct Result {
  int status = -1;
  std::string out, err;
};

/// The command with E2COOP_PLUGIN_PATH=path and E2COOP_FIXTURE_MARKER=marker.
Result run(const std::string& path, const std::string& marker, const std::vector<std::string>& args) {
  const std::string dir = freshDir("io");
  std::string command = "cd " + quote(kSource) + " && E2COOP_PLUGIN_PATH=" + quote(path) +
                        " E2COOP_FIXTURE_MARKER=" + quote(marker) + " " + quote(kBinary);
  for (const auto& a : args) command += " " + quote(a);
  command += " >" + quote(dir + "/out") + " 2>" + quote(dir + "/err") + " </dev/null";
  const int raw = std::system(command.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = readFile(dir + "/out");
  r.err = readFile(dir + "/err");
  fs::remove_all(dir);
  return r;
}

/// A planner configuration with no `plugins:` list: every module found through its manifest.
std::string config(const std::string& dir, const std::string& extra = "") {
  const std::string path = dir + "/planners.yaml";
  std::ofstream(path) << "planner_configs:\n  E2Coop: {type: e2coop/E2Coop}\n" << extra;
  return path;
}

/// A directory holding a foreign library without a manifest, and a broken module with one.
struct PluginDir {
  std::string dir = freshDir("path");
  std::string marker = dir + "/marker";
  PluginDir(bool broken) {
    fs::copy_file(kMarkerFixture, dir + "/libfixture_marker.so");
    if (!broken) return;
    std::ofstream(dir + "/libbroken.so") << std::string(200, 'x');
    std::ofstream(dir + "/broken.e2coop-plugin")
        << "name=broken\nlibrary=libbroken.so\napi_version=" << e2coop::kPluginApiVersion
        << "\ntype=broken/Broken|cannot be opened\n";
  }
  ~PluginDir() { fs::remove_all(dir); }
};

TEST(PluginManifestsCli, AForeignLibraryOnThePluginPathIsNeverOpened) {
  PluginDir d(false);
  const Result listing = run(d.dir, d.marker, {"planners", "--config", config(d.dir)});
  EXPECT_EQ(listing.status, 0) << listing.err;
  EXPECT_NE(listing.out.find("e2coop/E2Coop"), std::string::npos) << listing.out;
  EXPECT_EQ(listing.out.find("fixture_marker"), std::string::npos) << listing.out;
  const Result flight = run(d.dir, d.marker, {"run", kDemo, "--planner", "E2Coop", "--config", config(d.dir)});
  EXPECT_EQ(flight.status, 0) << flight.err;
  EXPECT_FALSE(fs::exists(d.marker)) << "the foreign library's constructor ran";
}

TEST(PluginManifestsCli, ABrokenModuleDoesNotAffectARunWithAnotherPlanner) {
  PluginDir d(true);
  const std::string cfg = config(d.dir, "  Broken: {type: broken/Broken}\n");
  const Result ok = run(d.dir, d.marker, {"run", kDemo, "--planner", "E2Coop", "--config", cfg});
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(ok.err.find("broken"), std::string::npos) << ok.err;
  EXPECT_FALSE(fs::exists(d.marker));
}

TEST(PluginManifestsCli, NeedingTheBrokenModuleExitsWith3AndTheDynamicLoadersMessage) {
  PluginDir d(true);
  const std::string cfg = config(d.dir, "  Broken: {type: broken/Broken}\n");
  const Result r = run(d.dir, d.marker, {"run", kDemo, "--planner", "Broken", "--config", cfg});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find(d.dir + "/libbroken.so: cannot load module ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("invalid ELF header"), std::string::npos) << r.err;  // dlerror's text
  EXPECT_EQ(r.err.find("Bad file descriptor"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.marker));
}

TEST(PluginManifestsCli, AWorldWritablePluginDirectoryIsRefusedWithAWarning) {
  PluginDir d(true);  // its broken module would fail `planners` if the directory were searched
  ASSERT_EQ(::chmod(d.dir.c_str(), 0777), 0);
  const std::string cfg = config(freshDir("cfg"));
  const Result r = run(d.dir, d.marker, {"planners", "--config", cfg});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("plugin directory " + fs::weakly_canonical(d.dir).string() +
                       " is world-writable"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("broken/Broken"), std::string::npos) << r.out;
}

}  // namespace
