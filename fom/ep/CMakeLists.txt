# heartemu_ep: electrophysiology. Monodomain (P1/P2, IMEX BDF1/BDF2, ICI/SVI, PETSc CG + AMG with
# prefix ep_), the anisotropic eikonal (fast iterative method on tetrahedra), the reaction-eikonal
# calcium transients, the conduction system, and the `ep` case kind.
heartemu_add_library(heartemu_ep
  SOURCES ep_parameters.cpp ionic_field.cpp ttp06_block.cpp monodomain.cpp eikonal.cpp
          reaction_eikonal.cpp ep_setup.cpp ep_pictures.cpp ep_driver.cpp
  LINKS heartemu_cell heartemu_fibers heartemu_mesh heartemu_fe heartemu_core heartemu::petsc heartemu::hdf5)
# The vectorised TTP06 block step: -ffast-math lets glibc's libmvec supply SIMD exp/log (the kernel has
# no NaN/inf logic; it agrees with the node-wise step to rounding, test_ionic_field.cpp).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(ttp06_block.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math;-fopenmp-simd")
endif()
