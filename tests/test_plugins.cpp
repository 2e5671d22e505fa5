// The plugin loader: real modules load and register; every broken module is refused with a
// PluginError naming the file and the reason, and leaves the registry as it was.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "e2coop/errors.hpp"
#include "e2coop/plugin.hpp"
#include "e2coop/plugin_loader.hpp"

namespace e2coop {
namespace {

std::string fixture(const std::string& name) {
  return std::string(E2COOP_BINARY_DIR) + "/tests/plugins/lib" + name + ".so";
}

void expectRefused(const std::string& path, const std::string& reason) {
  PlannerRegistry registry;
  PluginLoader loader;
  loader.load("e2coop_planners", registry);
  const auto before = registry.names();
  try {
    loader.load(path, registry);
    FAIL() << "loaded " << path;
  } catch (const PluginError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_EQ(registry.names(), before);
}

TEST(PluginLoader, LoadsTheBuiltModulesFromNextToTheExecutable) {
  PlannerRegistry registry;
  PluginLoader loader;
  const auto& m = loader.load("e2coop_planners", registry);
  EXPECT_EQ(m.name, "e2coop_planners");
  EXPECT_TRUE(registry.has("e2coop/E2Coop"));
  EXPECT_EQ(registry.get("e2coop/E2Coop").module, "e2coop_planners");
  auto planner = registry.get("e2coop/E2Coop").create();
  EXPECT_FALSE(planner->paramSpecs().empty());
  // Loading the same module again is a no-op, not a clash.
  loader.load("e2coop_planners", registry);
  const auto available = loader.availableModules();
  EXPECT_NE(std::find(available.begin(), available.end(), "e2coop_planners"), available.end());
}

TEST(PluginLoader, ModuleNotFoundNamesTheSearchPath) {
  PlannerRegistry registry;
  PluginLoader loader;
  try {
    loader.load("no_such_module", registry);
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_module: module not found"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("E2COOP_PLUGIN_PATH"), std::string::npos);
  }
}

TEST(PluginLoader, AFileThatIsNoLibraryIsRefused) {
  const std::string path = testing::TempDir() + "/libgarbage.so";
  std::ofstream(path) << "this is not an ELF file\n";
  expectRefused(path, "cannot load module");
}

TEST(PluginLoader, ALibraryWithoutTheEntryPointIsRefused) {
  expectRefused(fixture("fixture_no_entry"), "no 'e2coop_plugin' entry point");
}

TEST(PluginLoader, AModuleBuiltForAnotherApiVersionIsRefused) {
  expectRefused(fixture("fixture_old_api"),
                "plugin API version " + std::to_string(kPluginApiVersion + 41));
}

TEST(PluginLoader, AModuleRegisteringATakenTypeIsRefusedWhole) {
  expectRefused(fixture("fixture_clash"), "'e2coop/E2Coop' is already registered by e2coop_planners");
}

TEST(PluginLoader, AModuleWhoseRegistrationThrowsIsRefused) {
  expectRefused(fixture("fixture_throws"), "fixture refuses to register");
}

TEST(PluginLoader, PluginPathDirectoriesComeFirst) {
  const std::string dir = std::string(E2COOP_BINARY_DIR) + "/tests/plugins";
  ::setenv("E2COOP_PLUGIN_PATH", ("/nonexistent:" + dir).c_str(), 1);
  PluginLoader loader;
  ::unsetenv("E2COOP_PLUGIN_PATH");
  ASSERT_GE(loader.searchPath().size(), 2u);
  EXPECT_EQ(loader.searchPath()[1], std::filesystem::weakly_canonical(dir).string());
  const auto available = loader.availableModules();
  EXPECT_NE(std::find(available.begin(), available.end(), "fixture_clash"), available.end());
}

/// A fresh directory of mode 0700 under the test temporary directory.
std::string freshDir(const std::string& stem) {
  std::string pattern = testing::TempDir() + "e2coop_plugins_" + stem + "_XXXXXX";
  const char* made = ::mkdtemp(pattern.data());
  if (!made) throw std::runtime_error("mkdtemp failed");
  return made;
}

/// A copy of the fixture whose constructor writes $E2COOP_FIXTURE_MARKER, in `dir`.
std::string markerLibraryIn(const std::string& dir) {
  const std::string copy = dir + "/libfixture_marker.so";
  std::filesystem::copy_file(fixture("fixture_marker"), copy);
  return copy;
}

/// Runs `body` with E2COOP_PLUGIN_PATH=dir and E2COOP_FIXTURE_MARKER=marker.
template <class Body>
void withPath(const std::string& dir, const std::string& marker, Body body) {
  ::setenv("E2COOP_PLUGIN_PATH", dir.c_str(), 1);
  ::setenv("E2COOP_FIXTURE_MARKER", marker.c_str(), 1);
  body();
  ::unsetenv("E2COOP_PLUGIN_PATH");
  ::unsetenv("E2COOP_FIXTURE_MARKER");
}

TEST(PluginManifests, TheBuiltModulesHaveManifestsDeclaringTheirTypes) {
  const std::string dir = std::string(E2COOP_BINARY_DIR) + "/lib/e2coop/plugins";
  std::ifstream in(dir + "/e2coop_planners.e2coop-plugin");
  ASSERT_TRUE(in) << "no manifest next to libe2coop_planners.so";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("name=e2coop_planners\n"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("library=libe2coop_planners.so\n"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("api_version=" + std::to_string(kPluginApiVersion) + "\n"),
            std::string::npos) << text.str();
  EXPECT_NE(text.str().find("type=e2coop/E2Coop|"), std::string::npos) << text.str();
  EXPECT_EQ(PluginLoader::describe(dir + "/libe2coop_planners.so"), text.str());
}

TEST(PluginManifests, ASearchDeclaresTypesAndOpensAModuleOnlyWhenOneIsNeeded) {
  PlannerRegistry registry;
  PluginLoader loader;
  loader.loadAll({}, registry);
  ASSERT_TRUE(registry.has("e2coop/E2Coop"));
  EXPECT_EQ(registry.types().at("e2coop/E2Coop").module, "e2coop_planners");
  EXPECT_TRUE(registry.isPending("e2coop/E2Coop"));
  EXPECT_TRUE(loader.loaded().empty());
  const PlannerType& type = registry.get("e2coop/E2Coop");  // opens e2coop_planners
  EXPECT_EQ(type.module, "e2coop_planners");
  EXPECT_FALSE(registry.isPending("e2coop/E2Coop"));
  ASSERT_EQ(loader.loaded().size(), 1u);
  EXPECT_EQ(loader.loaded()[0].name, "e2coop_planners");
  EXPECT_FALSE(registry.types().at("e2coop/E2Coop").create()->paramSpecs().empty());
  // Loading it by name now is a no-op, not a clash.
  loader.load("e2coop_planners", registry);
  EXPECT_EQ(loader.loaded().size(), 1u);
}

TEST(PluginManifests, ALibraryWithoutAManifestIsNeverOpenedByASearch) {
  const std::string dir = freshDir("foreign");
  const std::string library = markerLibraryIn(dir);
  const std::string marker = dir + "/marker";
  withPath(dir, marker, [&] {
    PlannerRegistry registry;
    PluginLoader loader;
    loader.loadAll({}, registry);
    const auto available = loader.availableModules();
    EXPECT_EQ(std::find(available.begin(), available.end(), "fixture_marker"), available.end());
    try {
      loader.load("fixture_marker", registry);
      FAIL() << "found a module without a manifest";
    } catch (const PluginError& e) {
      EXPECT_NE(std::string(e.what()).find("has no manifest fixture_marker.e2coop-plugin"),
                std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(marker)) << "the foreign library's code ran";
    // The fixture does leave its mark when opened, by its path, as asked.
    loader.load(library, registry);
    EXPECT_TRUE(std::filesystem::exists(marker));
  });
}

TEST(PluginManifests, AManifestOfAnotherApiVersionIsRefusedWithoutOpeningTheLibrary) {
  const std::string dir = freshDir("old_api");
  markerLibraryIn(dir);
  const std::string manifest = dir + "/fixture_marker.e2coop-plugin";
  std::ofstream(manifest) << "name=fixture_marker\nlibrary=libfixture_marker.so\napi_version="
                          << kPluginApiVersion + 7 << "\ntype=fixture/Marker|leaves a mark\n";
  const std::string marker = dir + "/marker";
  const std::string reason = "declares plugin API version " + std::to_string(kPluginApiVersion + 7);
  withPath(dir, marker, [&] {
    PlannerRegistry registry;
    PluginLoader loader;
    for (const std::string& name : {std::string("fixture_marker"), manifest}) {
      try {
        loader.load(name, registry);
        FAIL() << "loaded " << name;
      } catch (const PluginError& e) {
        EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
      }
    }
    EXPECT_THROW(loader.loadAll({"fixture_marker"}, registry), PluginError);
    EXPECT_FALSE(registry.has("fixture/Marker"));
    // Found by the search, its types are declared and needing one gives the same refusal.
    loader.loadAll({}, registry);
    ASSERT_TRUE(registry.has("fixture/Marker"));
    try {
      registry.get("fixture/Marker");
      FAIL();
    } catch (const PluginError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(marker)) << "the library was opened";
  });
}

TEST(PluginManifests, ABrokenModuleFailsOnlyWhenNeededWithTheDynamicLoadersMessage) {
  const std::string dir = freshDir("broken");
  std::ofstream(dir + "/libbroken.so") << std::string(200, 'x');
  std::ofstream(dir + "/broken.e2coop-plugin")
      << "name=broken\nlibrary=libbroken.so\napi_version=" << kPluginApiVersion
      << "\ntype=broken/Broken|cannot be opened\n";
  withPath(dir, dir + "/marker", [&] {
    PlannerRegistry registry;
    PluginLoader loader;
    loader.loadAll({}, registry);
    EXPECT_FALSE(registry.get("e2coop/E2Coop").create()->paramSpecs().empty());
    try {
      registry.get("broken/Broken");
      FAIL();
    } catch (const PluginError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(dir + "/libbroken.so: cannot load module ("), std::string::npos) << what;
      EXPECT_NE(what.find("invalid ELF header"), std::string::npos) << what;  // dlerror's text
    }
    EXPECT_THROW(registry.types().at("broken/Broken").create(), PluginError);
  });
}

TEST(PluginManifests, AManifestThatDisagreesWithItsLibraryIsRefused) {
  const std::string dir = freshDir("disagree");
  std::filesystem::copy_file(fixture("fixture_faulty_planners"), dir + "/libfixture_faulty_planners.so");
  std::ofstream(dir + "/fixture_faulty_planners.e2coop-plugin")
      << "name=fixture_faulty_planners\nlibrary=libfixture_faulty_planners.so\napi_version="
      << kPluginApiVersion << "\ntype=fixture/Throws|always throws\n";
  PlannerRegistry registry;
  PluginLoader loader;
  try {
    loader.load(dir + "/fixture_faulty_planners.e2coop-plugin", registry);
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("regenerate the manifest"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(registry.names().empty());
}

TEST(PluginManifests, DirectoriesWritableByOthersAreNotSearched) {
  const std::string open_dir = freshDir("world");
  const std::string group_dir = freshDir("group");
  const std::string sticky_dir = freshDir("sticky");
  ASSERT_EQ(::chmod(open_dir.c_str(), 0777), 0);
  ASSERT_EQ(::chmod(group_dir.c_str(), 0770), 0);
  ASSERT_EQ(::chmod(sticky_dir.c_str(), 01777), 0);
  const std::string path = open_dir + ":" + group_dir + ":" + sticky_dir;
  ::setenv("E2COOP_PLUGIN_PATH", path.c_str(), 1);
  testing::internal::CaptureStderr();
  PluginLoader loader;
  const std::string err = testing::internal::GetCapturedStderr();
  ::unsetenv("E2COOP_PLUGIN_PATH");
  const auto& dirs = loader.searchPath();
  EXPECT_EQ(std::find(dirs.begin(), dirs.end(), open_dir), dirs.end());
  EXPECT_NE(err.find("plugin directory " + open_dir + " is world-writable"), std::string::npos) << err;
  EXPECT_NE(std::find(dirs.begin(), dirs.end(), sticky_dir), dirs.end());  // like /tmp
  // Group-writable counts unless the group is the owner's private group.
  struct stat st{};
  ASSERT_EQ(::stat(group_dir.c_str(), &st), 0);
  const bool listed = std::find(dirs.begin(), dirs.end(), group_dir) != dirs.end();
  EXPECT_EQ(listed, err.find("plugin directory " + group_dir + " is group-writable") == std::string::npos)
      << err;
}

}  // namespace
}  // namespace e2coop
