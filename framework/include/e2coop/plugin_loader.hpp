#pragma once
// Finds planner modules through their manifests and opens them when one of their types is needed.
//
// Search path, in order: the directories of E2COOP_PLUGIN_PATH (colon-separated),
// <exe>/../lib/e2coop/plugins (the build tree and any install), and <install prefix>/lib/e2coop/
// plugins. A directory writable by others (world-writable without the sticky bit, or group-writable
// by a group other than its owner's private group) is left out, with a one-line warning on stderr.
//
// A module `name` is known by its manifest `<name>.e2coop-plugin` in one of those directories (the
// first found wins): key=value lines giving its name, library file (next to the manifest), plugin
// API version and planner types (`type=NAME|one-line description`), written at build time by
// e2coop_add_plugin_manifest() (cmake/E2CoopPlugin.cmake), which runs `e2coop_plugin_manifest`
// on the built library. A library without a manifest is never opened by a search; a manifest for
// another API version is refused before its library is opened. The library is opened (dlopen) only
// when one of its types is needed: PlannerRegistry::get or the type's create().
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
  /// Every module with a manifest on the search path (first occurrence of each name), sorted.
  std::vector<std::string> availableModules() const;

  /// Opens the module `name` now and registers its types (resolving them when they were declared
  /// from its manifest). `name` is a module name on the search path, a path to a manifest, or a
  /// path to a library: its manifest next to it (`<dir>/<name>.e2coop-plugin` for lib<name>.so) is
  /// used when there is one, else the library named explicitly is opened as it is. Throws
  /// PluginError naming the file and the reason: not found, manifest unreadable or for another API
  /// version, not loadable (dlerror's message), no entry point, another API version, types other
  /// than the manifest's, a planner type already registered.
  const LoadedModule& load(const std::string& name, PlannerRegistry& registry);
  /// Declares the types of `names` from their manifests (a library path without a manifest is
  /// opened at once, as load() does), or of every module with a manifest on the search path when
  /// `names` is empty; no library is opened for a declared type until it is needed. With `names`,
  /// every problem found without opening (not found, bad manifest, API version, type clash) throws
  /// PluginError; in the search, a module with an unreadable manifest or a clashing type is skipped
  /// with a one-line warning on stderr, and one for another API version declares its types so that
  /// needing one of them throws the PluginError.
  void loadAll(const std::vector<std::string>& names, PlannerRegistry& registry);

  /// The modules opened so far through this loader (by load() or by a type of it being needed).
  const std::vector<LoadedModule>& loaded() const;

  /// The manifest text for the module library at `library` (opened to ask it): what
  /// `e2coop_plugin_manifest LIBRARY OUTPUT` writes. Throws PluginError as load() does; a module of
  /// another API version gets a manifest of that version with no types.
  static std::string describe(const std::string& library);

  /// The process's loader, which loads into PlannerRegistry::global(): every command uses this
  /// one, so a module is mapped once however many commands or flights ask for it.
  static PluginLoader& process();

 private:
  struct Located;
  struct State;
  Located find(const std::string& name) const;
  void declare(const Located& module, PlannerRegistry& registry, bool strict);
  std::vector<std::string> search_path_;
  std::shared_ptr<State> state_;  ///< shared with the declared types' openers
};

}  // namespace e2coop
