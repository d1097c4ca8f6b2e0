#pragma once
/// @file dynamic_module.hpp
/// Opening a heartemu module (a shared object loaded with dlopen on first use, so that processes
/// that do not need a heavy dependency never load it): the torch module
/// (surrogate/torch_plugin.hpp) and the gmsh module (fom/mesh/gmsh_module.hpp).

#include <string>

namespace heartemu {

/// Where to look for a module, in order: $`environment_variable` (if set and not empty), the path
/// the build put it at (`build_path`, if not empty), then `file_name` beside the executable and in
/// its ../lib.
struct ModuleSearch {
  std::string file_name;             ///< e.g. "libheartemu_gmsh_module.so"
  std::string environment_variable;  ///< e.g. "HEARTEMU_GMSH_MODULE"
  std::string build_path;
};

/// The handle of the first candidate that dlopen (RTLD_NOW | RTLD_LOCAL) opens, or nullptr; then
/// `tried` lists every candidate with why it failed (one "\n  path: reason" line each).
void* open_module(const ModuleSearch& search, std::string& tried);

}  // namespace heartemu
