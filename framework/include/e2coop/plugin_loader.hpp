#pragma once
// Finds and loads planner modules into a registry (Boost.DLL). Search path, in order:
// the directories of E2COOP_PLUGIN_PATH (colon-separated), <exe>/../lib/e2coop/plugins (the build
// tree and any install), and <install prefix>/lib/e2coop/plugins. A module is a file named
// lib<name>.so or <name>.so in one of them; the first found wins.

#include <memory>
#include <string>
#include <vector>

#include "e2coop/registry.hpp"

namespace e2coop {

struct LoadedModule {
  std::string name;   ///< from the module's PluginInfo
  std::string path;   ///< the file it was loaded from
  std::vector<std::string> types;  ///< planner types it registered
};

class PluginLoader {
 public:
  PluginLoader();
  ~PluginLoader();
  PluginLoader(const PluginLoader&) = delete;
  PluginLoader& operator=(const PluginLoader&) = delete;

  /// The directories searched, in order.
  const std::vector<std::string>& searchPath() const { return search_path_; }
  /// Every module file on the search path (first occurrence of each name).
  std::vector<std::string> availableModules() const;

  /// Loads the module `name` (a name on the search path, or a path to a file) and registers its
  /// types. Throws PluginError naming the file and the reason: not found, not loadable, no entry
  /// point, another API version, a planner type already registered.
  const LoadedModule& load(const std::string& name, PlannerRegistry& registry);
  /// Loads `names`, or every available module when `names` is empty.
  void loadAll(const std::vector<std::string>& names, PlannerRegistry& registry);

  const std::vector<LoadedModule>& loaded() const { return loaded_; }

  /// The process's loader, which loads into PlannerRegistry::global(): every command uses this
  /// one, so a module is mapped once however many commands or flights ask for it.
  static PluginLoader& process();

 private:
  std::string find(const std::string& name) const;
  struct Libraries;
  std::unique_ptr<Libraries> libraries_;  ///< keeps every loaded module mapped
  std::vector<std::string> search_path_;
  std::vector<LoadedModule> loaded_;
};

}  // namespace e2coop
