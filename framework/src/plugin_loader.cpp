#include "e2coop/plugin_loader.hpp"

#define BOOST_DLL_USE_STD_FS
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "e2coop/errors.hpp"
#include "e2coop/plugin.hpp"

namespace e2coop {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> splitPath(const char* value) {
  std::vector<std::string> out;
  if (!value) return out;
  std::stringstream in(value);
  std::string dir;
  while (std::getline(in, dir, ':'))
    if (!dir.empty()) out.push_back(dir);
  return out;
}

void addUnique(std::vector<std::string>& dirs, const fs::path& dir) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(dir, ec);
  const std::string s = (ec ? dir : canonical).string();
  for (const auto& d : dirs)
    if (d == s) return;
  dirs.push_back(s);
}

}  // namespace

/// Modules stay mapped until the process has exited: planners and registry entries whose code lives
/// in them may outlive any loader, down to static destructors, so they are never unloaded.
struct PluginLoader::Libraries {
  static std::vector<boost::dll::shared_library>& all() {
    static auto* libraries = new std::vector<boost::dll::shared_library>();  // never freed
    return *libraries;
  }
};

PluginLoader& PluginLoader::process() {
  static PluginLoader loader;
  return loader;
}

PluginLoader::PluginLoader() {
  for (const auto& dir : splitPath(std::getenv("E2COOP_PLUGIN_PATH"))) addUnique(search_path_, dir);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) addUnique(search_path_, exe.parent_path().parent_path() / "lib" / "e2coop" / "plugins");
  // Next to this library (the build tree's lib/ or an install prefix's lib directory).
  const fs::path self = boost::dll::this_line_location(ec);
  if (!ec) addUnique(search_path_, self.parent_path() / "e2coop" / "plugins");
}

PluginLoader::~PluginLoader() = default;

std::vector<std::string> PluginLoader::availableModules() const {
  std::vector<std::string> names;
  for (const auto& dir : search_path_) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.path().extension() != ".so") continue;
      std::string stem = entry.path().stem().string();
      if (stem.rfind("lib", 0) == 0) stem = stem.substr(3);
      bool seen = false;
      for (const auto& n : names) seen = seen || n == stem;
      if (!seen) names.push_back(stem);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string PluginLoader::find(const std::string& name) const {
  if (name.find('/') != std::string::npos) return name;  // a path
  for (const auto& dir : search_path_) {
    for (const std::string& file : {"lib" + name + ".so", name + ".so"}) {
      const fs::path candidate = fs::path(dir) / file;
      std::error_code ec;
      if (fs::is_regular_file(candidate, ec)) return candidate.string();
    }
  }
  std::string dirs;
  for (const auto& d : search_path_) dirs += (dirs.empty() ? "" : ":") + d;
  throw PluginError(name + ": module not found (searched " + (dirs.empty() ? "nothing" : dirs) +
                    "; E2COOP_PLUGIN_PATH adds directories)");
}

const LoadedModule& PluginLoader::load(const std::string& name, PlannerRegistry& registry) {
  const std::string path = find(name);
  for (const auto& m : loaded_)
    if (m.path == path) return m;

  boost::dll::shared_library library;
  std::error_code ec;
  library.load(fs::path(path), ec, boost::dll::load_mode::rtld_lazy);
  if (ec) throw PluginError(path + ": cannot load module (" + ec.message() + ")");
  if (!library.has(E2COOP_PLUGIN_ENTRY)) {
    throw PluginError(path + ": not an e2coop module (no '" E2COOP_PLUGIN_ENTRY "' entry point)");
  }
  const auto entry = library.get<const PluginInfo*()>(E2COOP_PLUGIN_ENTRY);
  const PluginInfo* info = entry();
  if (!info || info->api_version != kPluginApiVersion) {
    throw PluginError(path + ": built for plugin API version " +
                      std::to_string(info ? info->api_version : -1) + ", this host has version " +
                      std::to_string(kPluginApiVersion) + " (rebuild the module)");
  }
  // Register into a scratch registry first, so a clash leaves the real one untouched.
  PlannerRegistry scratch;
  try {
    info->register_planners(scratch);
  } catch (const std::exception& e) {
    throw PluginError(path + ": module failed to register its planners (" + e.what() + ")");
  }
  LoadedModule module{info->name ? info->name : name, path, {}};
  for (const auto& [type_name, type] : scratch.types()) {
    if (registry.has(type_name)) {
      throw PluginError(path + ": planner type '" + type_name + "' is already registered by " +
                        registry.get(type_name).module);
    }
    module.types.push_back(type_name);
  }
  for (const auto& [type_name, type] : scratch.types()) {
    PlannerType copy = type;
    copy.module = module.name;
    registry.add(std::move(copy));
  }
  Libraries::all().push_back(std::move(library));
  loaded_.push_back(std::move(module));
  return loaded_.back();
}

void PluginLoader::loadAll(const std::vector<std::string>& names, PlannerRegistry& registry) {
  for (const auto& name : names.empty() ? availableModules() : names) load(name, registry);
}

}  // namespace e2coop
