configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.hpp @ONLY)

# heartemu_core: parameters and units, case files, output contract, ODE integration.
# No MPI, no PETSc: the 0D and cell models and their tests use it without a parallel runtime.
file(GLOB HEARTEMU_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ode/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
heartemu_add_library(heartemu_core SOURCES ${HEARTEMU_CORE_SOURCES}
  LINKS heartemu::eigen heartemu::sundials heartemu::toml ${CMAKE_DL_LIBS})
target_include_directories(heartemu_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)

# heartemu_io: HDF5 output (parallel HDF5 pulls in MPI headers, so it is a library of its own).
file(GLOB HEARTEMU_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
if(HEARTEMU_IO_SOURCES)
  heartemu_add_library(heartemu_io SOURCES ${HEARTEMU_IO_SOURCES} LINKS heartemu_core heartemu::hdf5)
endif()
