# heartemu_surrogate: emulator models (latent neural ODE chambers), queries with the live 0D
# circulation, calibration, Sobol sensitivity, comparison (docs/emulators.md). It does not link
# libtorch: torch_backend.cpp is built into the torch module below.
file(GLOB HEARTEMU_SURROGATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM HEARTEMU_SURROGATE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/torch_backend.cpp)
heartemu_add_library(heartemu_surrogate SOURCES ${HEARTEMU_SURROGATE_SOURCES}
  LINKS heartemu_lumped heartemu_circulation heartemu_training heartemu::toml ${CMAKE_DL_LIBS})
# The per-step kernels: -ffast-math lets glibc's libmvec supply SIMD tanh/exp/cbrt/atan (simd_math.cpp,
# eliminated_chambers.cpp).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(simd_math.cpp eliminated_chambers.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math;-fopenmp-simd")
  # The loop steps (emulator_loop.cpp, emulator_loop_batch.cpp; lane_lu.hpp): their loops over lanes
  # are `omp simd`; IEEE semantics kept (they test their updates for NaN).
  set_source_files_properties(emulator_loop.cpp emulator_loop_batch.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd")
endif()

# heartemu_train: `heartemu train` (training/train/): datasets -> trajectories -> libtorch fit.
# Kept apart from heartemu_training (the ensemble tools); its libtorch fit is in the torch module.
heartemu_add_library(heartemu_train SOURCES
  ${PROJECT_SOURCE_DIR}/training/train/train.cpp
  ${PROJECT_SOURCE_DIR}/training/train/ru_response.cpp ${PROJECT_SOURCE_DIR}/training/train/ru_oracle.cpp
  ${PROJECT_SOURCE_DIR}/training/train/permissivity_sensitivity.cpp ${PROJECT_SOURCE_DIR}/training/train/closed_loop_fit.cpp
  LINKS heartemu_surrogate heartemu_training heartemu::toml)

# The torch module (surrogate/torch_plugin.hpp): the only code that links libtorch, loaded with
# dlopen on first use, so that a process that neither trains nor uses --backend torch does not pay
# libtorch's 0.61 s of start-up. It carries its own copy of the heartemu code it calls (the static
# libraries are position-independent for it).
add_library(heartemu_torch_plugin MODULE ${CMAKE_CURRENT_SOURCE_DIR}/torch_backend.cpp
  ${PROJECT_SOURCE_DIR}/training/train/train_torch.cpp)
target_compile_options(heartemu_torch_plugin PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(heartemu_torch_plugin PRIVATE heartemu_train heartemu_surrogate heartemu::torch)
set_source_files_properties(torch_plugin.cpp PROPERTIES COMPILE_DEFINITIONS
  "HEARTEMU_TORCH_PLUGIN_PATH=\"$<TARGET_FILE:heartemu_torch_plugin>\"")
