// The plugin loader: real modules load and register; every broken module is refused with a
// PluginError naming the file and the reason, and leaves the registry as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace e2coop
