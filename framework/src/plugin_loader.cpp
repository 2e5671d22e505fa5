#include "e2coop/plugin_loader.hpp"

#include <dlfcn.h>
#include <grp.h>
#include <pwd.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "e2coop/errors.hpp"
#include "e2coop/plugin.hpp"

namespace e2coop {
namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestExtension = ".e2coop-plugin";

std::vector<std::string> splitPath(const char* value) {
  std::vector<std::string> out;
  if (!value) return out;
  std::stringstream in(value);
  std::string dir;
  while (std::getline(in, dir, ':'))
    if (!dir.empty()) out.push_back(dir);
  return out;
}

std::string canonicalOf(const fs::path& p) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(p, ec);
  return (ec ? p : canonical).string();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// The directory's owner's private group (same name as the owner, its primary group, no other
/// members listed): group-writable by it is writable by the owner alone (Debian's rule for ssh).
bool isPrivateGroup(uid_t uid, gid_t gid) {
  const passwd* pw = ::getpwuid(uid);
  if (!pw || pw->pw_gid != gid) return false;
  const std::string user = pw->pw_name;
  const group* gr = ::getgrgid(gid);
  if (!gr || user != gr->gr_name) return false;
  return gr->gr_mem == nullptr || gr->gr_mem[0] == nullptr;
}

/// Why `dir` must not be searched (anyone else could plant a module in it), or "" when it may be.
std::string unsafeDirectory(const std::string& dir) {
  struct stat st{};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return "";
  if ((st.st_mode & S_IWOTH) && !(st.st_mode & S_ISVTX)) return "world-writable";
  if ((st.st_mode & S_IWGRP) && !isPrivateGroup(st.st_uid, st.st_gid)) return "group-writable";
  return "";
}

/// One-line warnings on stderr, each printed once per process.
void warnOnce(const std::string& message) {
  static std::mutex mutex;
  static auto* printed = new std::set<std::string>();  // never freed
  std::lock_guard<std::mutex> lock(mutex);
  if (!printed->insert(message).second) return;
  std::cerr << "e2coop: warning: " << message << "\n";
}

struct Manifest {
  std::string file;     ///< the manifest's path
  std::string name;     ///< the module's name
  std::string library;  ///< the library's path (next to the manifest)
  int api_version = -1;
  std::vector<std::pair<std::string, std::string>> types;  ///< name, description
};

Manifest readManifest(const fs::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw PluginError(file.string() + ": cannot read the module manifest (" +
                      std::strerror(errno) + ")");
  }
  Manifest m;
  m.file = file.string();
  auto bad = [&](int line, const std::string& why) {
    return PluginError(m.file + ": line " + std::to_string(line) + ": " + why +
                       " (regenerate the manifest with e2coop_plugin_manifest)");
  };
  bool has_api = false;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw bad(n, "expected KEY=VALUE");
    const std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    if (key == "name") {
      m.name = value;
    } else if (key == "library") {
      if (value.empty() || value.find('/') != std::string::npos)
        throw bad(n, "library must be a file name (next to the manifest)");
      m.library = (file.parent_path() / value).string();
    } else if (key == "api_version") {
      char* end = nullptr;
      errno = 0;
      const long v = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || errno != 0 || v < 0 || v > 1000000)
        throw bad(n, "api_version must be a whole number");
      m.api_version = static_cast<int>(v);
      has_api = true;
    } else if (key == "type") {
      const auto bar = value.find('|');
      const std::string type = trim(value.substr(0, bar));
      if (type.empty()) throw bad(n, "type without a name");
      for (const auto& t : m.types)
        if (t.first == type) throw bad(n, "type '" + type + "' listed twice");
      m.types.emplace_back(type, bar == std::string::npos ? "" : trim(value.substr(bar + 1)));
    }  // other keys: left to later versions of the format
  }
  if (m.name.empty()) throw bad(0, "no 'name'");
  if (m.library.empty()) throw bad(0, "no 'library'");
  if (!has_api) throw bad(0, "no 'api_version'");
  return m;
}

std::string apiMismatch(const Manifest& m) {
  return m.library + ": manifest " + m.file + " declares plugin API version " +
         std::to_string(m.api_version) + ", this host has version " +
         std::to_string(kPluginApiVersion) + " (rebuild the module and its manifest)";
}

/// dlopen, with dlerror's own message on failure.
void* openLibrary(const std::string& path) {
  ::dlerror();
  void* handle = ::dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
  if (!handle) {
    const char* error = ::dlerror();
    throw PluginError(path + ": cannot load module (" + (error ? error : "dlopen failed") + ")");
  }
  return handle;
}

const PluginInfo* entryOf(void* handle, const std::string& path) {
  ::dlerror();
  void* symbol = ::dlsym(handle, E2COOP_PLUGIN_ENTRY);
  if (!symbol) {
    ::dlclose(handle);
    throw PluginError(path + ": not an e2coop module (no '" E2COOP_PLUGIN_ENTRY "' entry point)");
  }
  const auto entry = reinterpret_cast<const PluginInfo* (*)()>(symbol);
  return entry();
}

void registerInto(const PluginInfo* info, const std::string& path, PlannerRegistry& scratch) {
  try {
    info->register_planners(scratch);
  } catch (const std::exception& e) {
    throw PluginError(path + ": module failed to register its planners (" + e.what() + ")");
  }
}

/// An opened module and its types as it registered them.
struct Opened {
  std::string name;
  std::string path;
  PlannerRegistry types;
};

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

/// Opens `path` once per process. Modules stay mapped until the process has exited: planners and
/// registry entries whose code lives in them may outlive any loader, down to static destructors.
const Opened& openModule(const std::string& path, const Manifest* manifest) {
  static std::mutex mutex;
  static auto* opened = new std::map<std::string, Opened*>();  // never freed
  std::lock_guard<std::mutex> lock(mutex);
  const std::string key = canonicalOf(path);
  if (const auto it = opened->find(key); it != opened->end()) return *it->second;

  void* handle = openLibrary(path);
  const PluginInfo* info = entryOf(handle, path);
  if (!info || info->api_version != kPluginApiVersion) {
    throw PluginError(path + ": built for plugin API version " +
                      std::to_string(info ? info->api_version : -1) + ", this host has version " +
                      std::to_string(kPluginApiVersion) + " (rebuild the module)");
  }
  // Register into a scratch registry first, so a clash leaves the real one untouched.
  auto module = std::make_unique<Opened>();
  registerInto(info, path, module->types);
  module->name = info->name ? info->name : fs::path(path).stem().string();
  module->path = path;
  if (manifest) {
    std::vector<std::string> declared;
    for (const auto& t : manifest->types) declared.push_back(t.first);
    std::sort(declared.begin(), declared.end());
    if (declared != module->types.names() || manifest->name != module->name) {
      throw PluginError(path + ": module '" + module->name + "' registers planner types " +
                        joined(module->types.names()) + " but its manifest " + manifest->file +
                        " says module '" + manifest->name + "' with " + joined(declared) +
                        " (regenerate the manifest)");
    }
  }
  PlannerRegistry stamped;  // every entry names the module that registered it
  for (const auto& [type_name, type] : module->types.types()) {
    PlannerType copy = type;
    copy.module = module->name;
    stamped.add(std::move(copy));
  }
  module->types = std::move(stamped);
  return *opened->emplace(key, module.release()).first->second;
}

}  // namespace

struct PluginLoader::Located {
  std::string library;              ///< the library's path
  std::optional<Manifest> manifest;  ///< none for a library named by its path without one
};

struct PluginLoader::State {
  std::mutex mutex;
  std::vector<LoadedModule> loaded;
  const LoadedModule& record(const Opened& module) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& m : loaded)
      if (m.path == module.path) return m;
    loaded.push_back({module.name, module.path, module.types.names()});
    return loaded.back();
  }
};

PluginLoader& PluginLoader::process() {
  static PluginLoader loader;
  return loader;
}

PluginLoader::PluginLoader() : state_(std::make_shared<State>()) {
  std::vector<fs::path> dirs;
  for (const auto& dir : splitPath(std::getenv("E2COOP_PLUGIN_PATH"))) dirs.emplace_back(dir);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "lib" / "e2coop" / "plugins");
  // Next to this library (the build tree's lib/ or an install prefix's lib directory).
  Dl_info self{};
  if (::dladdr(reinterpret_cast<void*>(&PluginLoader::process), &self) && self.dli_fname)
    dirs.push_back(fs::path(canonicalOf(self.dli_fname)).parent_path() / "e2coop" / "plugins");
  for (const auto& dir : dirs) {
    const std::string s = canonicalOf(dir);
    if (std::find(search_path_.begin(), search_path_.end(), s) != search_path_.end()) continue;
    const std::string unsafe = unsafeDirectory(s);
    if (!unsafe.empty()) {
      warnOnce("plugin directory " + s + " is " + unsafe + " (anyone could plant a module in it): "
               "not searched");
      continue;
    }
    search_path_.push_back(s);
  }
}

PluginLoader::~PluginLoader() = default;

const std::vector<LoadedModule>& PluginLoader::loaded() const { return state_->loaded; }

namespace {

/// Every manifest on `dirs`, the first of each module name, in search order.
std::vector<std::pair<std::string, fs::path>> manifestsOn(const std::vector<std::string>& dirs) {
  std::vector<std::pair<std::string, fs::path>> found;
  for (const auto& dir : dirs) {
    std::error_code ec;
    std::vector<fs::path> here;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.path().extension() == kManifestExtension) here.push_back(entry.path());
    std::sort(here.begin(), here.end());
    for (const auto& p : here) {
      const std::string stem = p.stem().string();
      const bool seen = std::any_of(found.begin(), found.end(),
                                    [&](const auto& f) { return f.first == stem; });
      if (!seen) found.emplace_back(stem, p);
    }
  }
  return found;
}

}  // namespace

std::vector<std::string> PluginLoader::availableModules() const {
  std::vector<std::string> names;
  for (const auto& [name, path] : manifestsOn(search_path_)) names.push_back(name);
  std::sort(names.begin(), names.end());
  return names;
}

PluginLoader::Located PluginLoader::find(const std::string& name) const {
  std::error_code ec;
  if (name.find('/') != std::string::npos) {  // a path
    const fs::path p(name);
    if (p.extension() == kManifestExtension) {
      Manifest m = readManifest(p);
      return {m.library, std::move(m)};
    }
    std::string stem = p.stem().string();
    std::vector<fs::path> candidates;
    if (stem.rfind("lib", 0) == 0) candidates.push_back(p.parent_path() / (stem.substr(3) + kManifestExtension));
    candidates.push_back(p.parent_path() / (stem + kManifestExtension));
    for (const auto& c : candidates) {
      if (!fs::is_regular_file(c, ec)) continue;
      Manifest m = readManifest(c);
      if (fs::equivalent(m.library, p, ec)) return {name, std::move(m)};
    }
    return {name, std::nullopt};
  }
  for (const auto& dir : search_path_) {
    const fs::path manifest = fs::path(dir) / (name + kManifestExtension);
    if (fs::is_regular_file(manifest, ec)) {
      Manifest m = readManifest(manifest);
      return {m.library, std::move(m)};
    }
  }
  std::string hint;
  for (const auto& dir : search_path_) {
    for (const std::string& file : {"lib" + name + ".so", name + ".so"}) {
      const fs::path candidate = fs::path(dir) / file;
      if (hint.empty() && fs::is_regular_file(candidate, ec)) {
        hint = "; " + candidate.string() + " has no manifest " + name + kManifestExtension +
               " next to it, and a library is found by its manifest only";
      }
    }
  }
  std::string dirs;
  for (const auto& d : search_path_) dirs += (dirs.empty() ? "" : ":") + d;
  throw PluginError(name + ": module not found (searched " + (dirs.empty() ? "nothing" : dirs) +
                    "; E2COOP_PLUGIN_PATH adds directories" + hint + ")");
}

const LoadedModule& PluginLoader::load(const std::string& name, PlannerRegistry& registry) {
  const Located located = find(name);
  if (located.manifest && located.manifest->api_version != kPluginApiVersion)
    throw PluginError(apiMismatch(*located.manifest));
  const Opened& module = openModule(located.library, located.manifest ? &*located.manifest : nullptr);
  for (const auto& [type_name, type] : module.types.types()) {
    if (!registry.has(type_name)) continue;
    const std::string& owner = registry.types().at(type_name).module;
    if (owner != module.name) {
      throw PluginError(module.path + ": planner type '" + type_name +
                        "' is already registered by " + owner);
    }
  }
  for (const auto& [type_name, type] : module.types.types()) {
    if (!registry.has(type_name)) {
      registry.add(type);
    } else if (registry.isPending(type_name)) {
      registry.get(type_name);  // declared from the manifest: opened now
    }  // else registered by this module already
  }
  return state_->record(module);
}

void PluginLoader::declare(const Located& located, PlannerRegistry& registry, bool strict) {
  const Manifest& m = *located.manifest;
  const bool api_ok = m.api_version == kPluginApiVersion;
  if (!api_ok && strict) throw PluginError(apiMismatch(m));
  for (const auto& [type_name, description] : m.types) {
    if (!registry.has(type_name)) continue;
    const std::string& owner = registry.types().at(type_name).module;
    if (owner == m.name) continue;
    const std::string clash = m.library + ": planner type '" + type_name +
                              "' is already registered by " + owner;
    if (strict) throw PluginError(clash);
    warnOnce(clash + " (manifest " + m.file + "): module skipped");
    return;
  }
  for (const auto& [type_name, description] : m.types) {
    if (registry.has(type_name)) continue;
    std::function<const PlannerType&()> open;
    if (api_ok) {
      open = [state = state_, m, type_name = type_name]() -> const PlannerType& {
        const Opened& module = openModule(m.library, &m);
        state->record(module);
        return module.types.get(type_name);
      };
    } else {
      open = [error = apiMismatch(m)]() -> const PlannerType& { throw PluginError(error); };
    }
    registry.declare({type_name, description, m.name, {}, {}}, std::move(open));
  }
}

void PluginLoader::loadAll(const std::vector<std::string>& names, PlannerRegistry& registry) {
  if (names.empty()) {
    for (const auto& [name, path] : manifestsOn(search_path_)) {
      try {
        Manifest m = readManifest(path);
        declare({m.library, std::move(m)}, registry, false);
      } catch (const PluginError& e) {
        warnOnce(std::string(e.what()) + ": module skipped");
      }
    }
    return;
  }
  for (const auto& name : names) {
    const Located located = find(name);
    if (located.manifest) {
      declare(located, registry, true);
    } else {
      load(name, registry);  // a library named by its path, without a manifest: opened as asked
    }
  }
}

std::string PluginLoader::describe(const std::string& library) {
  void* handle = openLibrary(library);
  const PluginInfo* info = entryOf(handle, library);
  if (!info) throw PluginError(library + ": the entry point returned no module information");
  std::ostringstream out;
  out << "# e2coop planner module manifest, written by e2coop_plugin_manifest from the built library.\n"
      << "# The loader reads it instead of opening the library, until one of these types is needed.\n"
      << "name=" << (info->name ? info->name : fs::path(library).stem().string()) << "\n"
      << "library=" << fs::path(library).filename().string() << "\n"
      << "api_version=" << info->api_version << "\n";
  if (info->api_version == kPluginApiVersion) {
    PlannerRegistry scratch;
    registerInto(info, library, scratch);
    for (const auto& [type_name, type] : scratch.types()) {
      std::string description = type.description;
      std::replace(description.begin(), description.end(), '\n', ' ');
      out << "type=" << type_name << "|" << description << "\n";
    }
  }
  return out.str();
}

}  // namespace e2coop
