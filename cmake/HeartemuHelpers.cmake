include_guard(GLOBAL)

# heartemu_add_library(NAME SOURCES ... LINKS ...): a module library; sources include each other as
# "core/x.hpp", "fom/circulation/y.hpp" (the repository root is the include root).
function(heartemu_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINKS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  # Position-independent: the torch module (surrogate/CMakeLists.txt) links them into a shared object.
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  target_link_libraries(${name} PUBLIC ${ARG_LINKS})
endfunction()

# heartemu_add_gtest(NAME SOURCES ... LINKS ... LABELS ...): a GoogleTest program whose tests are
# registered one by one with ctest, carrying the given labels (unit, verification, mpi, slow).
function(heartemu_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LINKS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LINKS} GTest::gtest GTest::gtest_main)
  # The gmsh module (fom/mesh/gmsh_module.hpp) is loaded at run time by whatever generates a mesh.
  if(TARGET heartemu_gmsh_module)
    add_dependencies(${name} heartemu_gmsh_module)
  endif()
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE
    HEARTEMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HEARTEMU_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # A test of the emulator or of training may load the torch module (surrogate/torch_plugin.hpp).
  if(TARGET heartemu_torch_plugin AND ("heartemu_surrogate" IN_LIST ARG_LINKS OR "heartemu_train" IN_LIST ARG_LINKS))
    add_dependencies(${name} heartemu_torch_plugin)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  include(GoogleTest)
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()
