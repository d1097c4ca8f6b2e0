# heartemu_mesh: serial tetrahedral meshes (.msh import, statistics, XDMF/HDF5 output, SVG pictures)
# and the distributed DMPlex mesh with region/boundary labels. The gmsh/OpenCASCADE generators and
# the .msh import are in the gmsh module below, loaded on first use (gmsh_module.hpp).
heartemu_add_library(heartemu_mesh
  SOURCES tet_mesh.cpp mesh_statistics.cpp mesh.cpp mesh_output.cpp surface_picture.cpp mesh_parameters.cpp gmsh_module.cpp
  LINKS heartemu_fe heartemu_core heartemu::petsc heartemu::hdf5 ${CMAKE_DL_LIBS})

# The gmsh module: the generators themselves, with their own copy of the heartemu code they call
# (the static libraries are position-independent). -Bsymbolic: its calls bind to its own copies.
add_library(heartemu_gmsh_module MODULE gmsh_geometry.cpp four_chamber.cpp gmsh_module_entry.cpp)
target_include_directories(heartemu_gmsh_module PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(heartemu_gmsh_module PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(heartemu_gmsh_module PRIVATE heartemu_mesh heartemu::gmsh)
target_link_options(heartemu_gmsh_module PRIVATE -Wl,-Bsymbolic)
set_source_files_properties(gmsh_module.cpp PROPERTIES COMPILE_DEFINITIONS
  "HEARTEMU_GMSH_MODULE_PATH=\"$<TARGET_FILE:heartemu_gmsh_module>\"")
# (Programs that generate meshes depend on the module: apps/, benchmarks/ and every test program,
# cmake/HeartemuHelpers.cmake.)
