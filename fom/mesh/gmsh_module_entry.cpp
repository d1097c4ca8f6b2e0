// The entry point of libheartemu_gmsh_module.so (gmsh_module.hpp): the table of the generators
// compiled into the module with gmsh_geometry.cpp and four_chamber.cpp.
#include "fom/mesh/gmsh_module.hpp"

extern "C" __attribute__((visibility("default"))) const heartemu::mesh::GmshGenerators* heartemu_gmsh_generators() {
  using namespace heartemu::mesh;
  static const GmshGenerators table{&generate_land_lv, &generate_biventricle, &generate_box_gmsh, &import_msh,
                                    &generate_four_chamber};
  return &table;
}
