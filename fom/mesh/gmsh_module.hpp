#pragma once
/// @file gmsh_module.hpp
/// The gmsh generators (gmsh_geometry.hpp, four_chamber.hpp) live in a module loaded with dlopen on
/// first use, libheartemu_gmsh_module.so (fom/mesh/CMakeLists.txt), so that a process that generates
/// or imports no mesh does not load gmsh and OpenCASCADE: linked in, they took 0.21 of the 0.26 s
/// that the dynamic loader spent on every `heartemu` command (measured 2026-12-25: an empty program
/// linked with PETSc, HDF5, MPI, SUNDIALS, toml++ and gmsh starts in 0.26 s, without gmsh in 0.05 s).
/// The public functions keep their declarations; in the main libraries they forward to the module
/// (gmsh_module.cpp), in the module they are the generators themselves. Internal to fom/mesh.
///
/// The module is found at $HEARTEMU_GMSH_MODULE, at its build-tree path, or beside the executable
/// (or in ../lib).

#include <string>
#include <vector>

#include "fom/mesh/four_chamber.hpp"
#include "fom/mesh/gmsh_geometry.hpp"

namespace heartemu::mesh {

/// The module's entry points (one version of this table: the module and its loader are built
/// together).
struct GmshGenerators {
  TetMesh (*land_lv)(const LandLvShape&, const GmshMeshing&);
  TetMesh (*biventricle)(const BiventricleShape&, const GmshMeshing&);
  TetMesh (*box)(double, double, double, const GmshMeshing&, const std::string&);
  TetMesh (*import_msh)(const std::string&, const std::vector<PhysicalTag>&, double);
  TetMesh (*four_chamber)(const FourChamberShape&, const GmshMeshing&, HeartDomain);
};

/// The module's table (loads the module on the first call; std::runtime_error if it cannot).
const GmshGenerators& gmsh_generators();

}  // namespace heartemu::mesh

/// The module's one exported symbol.
extern "C" const heartemu::mesh::GmshGenerators* heartemu_gmsh_generators();
