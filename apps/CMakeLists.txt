# The `heartemu` command: thin CLI11 front end over heartemu_app_lib (one function per subcommand).
# The default case is embedded at build time from cases/lumped/rdq20_E.toml (the lumped RDQ20 heart,
# seed Table 2 column E; docs/models/lumped_heart.md).
set(DEFAULT_CASE_FILE ${PROJECT_SOURCE_DIR}/cases/lumped/rdq20_E.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DEFAULT_CASE_FILE})
file(READ ${DEFAULT_CASE_FILE} HEARTEMU_DEFAULT_CASE_TEXT)
configure_file(default_case.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_case.hpp @ONLY)

heartemu_add_library(heartemu_app_lib SOURCES commands.cpp
  LINKS heartemu_circulation heartemu_cell heartemu_lumped heartemu_io)
target_include_directories(heartemu_app_lib PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# design / snapshots / dataset subcommands (apps/workflow_commands.cpp) over heartemu_training.
target_sources(heartemu_app_lib PRIVATE workflow_commands.cpp)
target_link_libraries(heartemu_app_lib PUBLIC heartemu_training)

# mesh subcommands (apps/mesh_commands.cpp) over heartemu_mesh.
target_sources(heartemu_app_lib PRIVATE mesh_commands.cpp)
target_link_libraries(heartemu_app_lib PUBLIC heartemu_mesh heartemu_fibers)
# ep case kind (fom/ep).
target_link_libraries(heartemu_app_lib PUBLIC heartemu_ep)

# emulator subcommands (apps/emulator_commands.cpp) over heartemu_surrogate and heartemu_train.
target_sources(heartemu_app_lib PRIVATE emulator_commands.cpp)
target_link_libraries(heartemu_app_lib PUBLIC heartemu_train heartemu_surrogate)

add_executable(heartemu heartemu.cpp)
target_link_libraries(heartemu PRIVATE heartemu_app_lib heartemu::cli11)
# `train` and `query --backend torch` load the torch module (surrogate/torch_plugin.hpp) at run time:
# build it with the command (scripts/run_default.sh builds this target only).
add_dependencies(heartemu heartemu_torch_plugin heartemu_gmsh_module)
