// The loader of the gmsh module and the public generators as forwarders to it (gmsh_module.hpp).
#include "fom/mesh/gmsh_module.hpp"

#include <dlfcn.h>

#include <stdexcept>

#include "core/dynamic_module.hpp"

#ifndef HEARTEMU_GMSH_MODULE_PATH
#define HEARTEMU_GMSH_MODULE_PATH ""
#endif

namespace heartemu::mesh {

namespace {

const GmshGenerators& load() {
  std::string tried;
  if (void* handle = open_module({"libheartemu_gmsh_module.so", "HEARTEMU_GMSH_MODULE", HEARTEMU_GMSH_MODULE_PATH}, tried)) {
    using Entry = const GmshGenerators* (*)();
    if (auto entry = reinterpret_cast<Entry>(dlsym(handle, "heartemu_gmsh_generators"))) return *entry();
    tried += "\n  (opened, but it has no entry point heartemu_gmsh_generators)";
  }
  throw std::runtime_error(
      "the gmsh module libheartemu_gmsh_module.so (mesh generation and .msh import) could not be loaded; set "
      "HEARTEMU_GMSH_MODULE to its path. Tried:" + tried);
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
