# Benchmark programs (Google Benchmark). How to run and what they measure: docs/benchmarks.md.
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark QUIET)
endif()
if(NOT TARGET benchmark::benchmark)
  message(STATUS "heartemu: Google Benchmark not found; benchmarks/ not built")
  return()
endif()

# circulation_benchmark: heartbeats/s of the reference closed loop, library integrators against a
# hand-written forward-Euler baseline (benchmarks/run_circulation.sh prints the table).
add_executable(circulation_benchmark circulation_benchmark.cpp)
target_link_libraries(circulation_benchmark PRIVATE heartemu_circulation benchmark::benchmark)
target_compile_options(circulation_benchmark PRIVATE -Wall -Wextra)

# lumped_benchmark: ms per heartbeat of the lumped heart (RDQ20 in all four chambers) at its limit
# cycle, with the elastance heart of the same circuit as the baseline (docs/models/lumped_heart.md §6).
if(TARGET heartemu_lumped)
  add_executable(lumped_benchmark lumped_benchmark.cpp)
  target_link_libraries(lumped_benchmark PRIVATE heartemu_lumped benchmark::benchmark)
  target_compile_options(lumped_benchmark PRIVATE -Wall -Wextra)
  target_compile_definitions(lumped_benchmark PRIVATE HEARTEMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HEARTEMU_BINARY_DIR="${PROJECT_BINARY_DIR}")
endif()

# ensemble_benchmark: ensemble overhead per sample (scheduling, child process, HDF5 + checksums,
# manifest) against the bare FOM run time; benchmarks/run_ensemble.sh adds the 1 -> 2 rank speedup.
if(TARGET heartemu_training)
  add_executable(ensemble_benchmark ensemble_benchmark.cpp)
  target_link_libraries(ensemble_benchmark PRIVATE heartemu_training heartemu_circulation)
  if(TARGET heartemu_lumped)
    target_link_libraries(ensemble_benchmark PRIVATE heartemu_lumped)
    target_compile_definitions(ensemble_benchmark PRIVATE HEARTEMU_HAS_LUMPED=1)
  endif()
  target_compile_options(ensemble_benchmark PRIVATE -Wall -Wextra)
  target_compile_definitions(ensemble_benchmark PRIVATE HEARTEMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# mesh_benchmark: gmsh generation time of the Land LV, biventricle and four-chamber solid/fluid (assembly: fe_benchmark)
add_executable(mesh_benchmark mesh_benchmark.cpp)
target_link_libraries(mesh_benchmark PRIVATE heartemu_mesh heartemu_fe benchmark::benchmark)
add_dependencies(mesh_benchmark heartemu_gmsh_module)
target_compile_options(mesh_benchmark PRIVATE -Wall -Wextra)

# fe_benchmark: P1/P2 stiffness and orthotropic assembly rates (elements/s) on the Land LV at h = 1
# and 0.5 mm, 1 vs 2 ranks, LDRB fibre time, and a plain Eigen-triplet assembly as the same-run
# baseline (benchmarks/run_fe.sh prints the table).
if(TARGET heartemu_fibers)
  add_executable(fe_benchmark fe_benchmark.cpp)
  target_link_libraries(fe_benchmark PRIVATE heartemu_fibers heartemu_mesh heartemu_fe benchmark::benchmark)
  add_dependencies(fe_benchmark heartemu_gmsh_module)
  target_compile_options(fe_benchmark PRIVATE -Wall -Wextra)
endif()

# emulator_benchmark: ms per heartbeat of the shipped emulator (models/lumped_emulator.json) against
# the lumped FOM in the same process, and batch heartbeats/s (docs/emulators.md §7).
if(TARGET heartemu_surrogate)
  add_executable(emulator_benchmark emulator_benchmark.cpp)
  target_link_libraries(emulator_benchmark PRIVATE heartemu_surrogate heartemu_lumped benchmark::benchmark)
  add_dependencies(emulator_benchmark heartemu_torch_plugin)  # its torch-backend case loads the module
  target_compile_options(emulator_benchmark PRIVATE -Wall -Wextra)
  target_compile_definitions(emulator_benchmark PRIVATE HEARTEMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# ep_benchmark: monodomain cost per step and per DOF on the Niederer slab (1 or 2 ranks, hypre / GAMG /
# Jacobi), eikonal and reaction-eikonal cost on the same mesh (docs/models/electrophysiology.md §6).
if(TARGET heartemu_ep)
  add_executable(ep_benchmark ep_benchmark.cpp)
  target_link_libraries(ep_benchmark PRIVATE heartemu_ep)
  add_dependencies(ep_benchmark heartemu_gmsh_module)
  target_compile_options(ep_benchmark PRIVATE -Wall -Wextra)
  target_compile_definitions(ep_benchmark PRIVATE HEARTEMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
