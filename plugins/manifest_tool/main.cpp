// e2coop_plugin_manifest LIBRARY OUTPUT: opens the built planner module LIBRARY, asks it for its
// name, plugin API version and planner types, and writes its manifest to OUTPUT (the loader finds
// modules by their manifests and opens a library only when one of its types is needed). Run at
// build time by e2coop_add_plugin_manifest() (cmake/E2CoopPlugin.cmake).
#include <cstdio>
#include <fstream>
#include <iostream>

#include "e2coop/errors.hpp"
#include "e2coop/plugin_loader.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: e2coop_plugin_manifest LIBRARY OUTPUT\n";
    return 2;
  }
  const std::string output = argv[2];
  try {
    const std::string text = e2coop::PluginLoader::describe(argv[1]);
    const std::string partial = output + ".partial";
    {
      std::ofstream out(partial, std::ios::trunc);
      out << text;
      out.flush();
      if (!out) {
        std::cerr << "e2coop_plugin_manifest: " << partial << ": cannot write\n";
        return 1;
      }
    }
    if (std::rename(partial.c_str(), output.c_str()) != 0) {
      std::cerr << "e2coop_plugin_manifest: " << output << ": cannot write\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "e2coop_plugin_manifest: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
