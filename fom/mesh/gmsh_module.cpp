// The loader of the gmsh module and the public generators as forwarders to it (gmsh_module.hpp).
#include "fom/mesh/gmsh_module.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#ifndef HEARTEMU_GMSH_MODULE_PATH
#define HEARTEMU_GMSH_MODULE_PATH ""
#endif

namespace heartemu::mesh {

namespace {

constexpr const char* kModuleName = "libheartemu_gmsh_module.so";

std::string executable_directory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

const GmshGenerators& load() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("HEARTEMU_GMSH_MODULE"); env && *env) candidates.push_back(env);
  if (*HEARTEMU_GMSH_MODULE_PATH) candidates.push_back(HEARTEMU_GMSH_MODULE_PATH);
  if (const std::string dir = executable_directory(); !dir.empty()) {
    candidates.push_back(dir + "/" + kModuleName);
    candidates.push_back(dir + "/../lib/" + kModuleName);
  }
  std::string tried;
  for (const auto& path : candidates) {
    if (!std::filesystem::exists(path)) {
      tried += "\n  " + path + ": not found";
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      tried += "\n  " + path + ": " + dlerror();
      continue;
    }
    using Entry = const GmshGenerators* (*)();
    if (auto entry = reinterpret_cast<Entry>(dlsym(handle, "heartemu_gmsh_generators"))) return *entry();
    tried += "\n  " + path + ": no entry point heartemu_gmsh_generators";
  }
  throw std::runtime_error(std::string("the gmsh module ") + kModuleName +
                           " (mesh generation and .msh import) could not be loaded; set HEARTEMU_GMSH_MODULE to its path. Tried:" +
                           tried);
}

}  // namespace

const GmshGenerators& gmsh_generators() {
  static const GmshGenerators& table = load();
  return table;
}

TetMesh generate_land_lv(const LandLvShape& shape, const GmshMeshing& meshing) {
  return gmsh_generators().land_lv(shape, meshing);
}

TetMesh generate_biventricle(const BiventricleShape& shape, const GmshMeshing& meshing) {
  return gmsh_generators().biventricle(shape, meshing);
}

TetMesh generate_box_gmsh(double Lx, double Ly, double Lz, const GmshMeshing& meshing, const std::string& region_name) {
  return gmsh_generators().box(Lx, Ly, Lz, meshing, region_name);
}

TetMesh import_msh(const std::string& path, const std::vector<PhysicalTag>& table, double scale) {
  return gmsh_generators().import_msh(path, table, scale);
}

TetMesh generate_four_chamber(const FourChamberShape& shape, const GmshMeshing& meshing, HeartDomain domain) {
  return gmsh_generators().four_chamber(shape, meshing, domain);
}

}  // namespace heartemu::mesh
