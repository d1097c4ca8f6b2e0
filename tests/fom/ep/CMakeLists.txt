# Electrophysiology (fom/ep): eikonal exactness and convergence, ionic field and reaction-eikonal,
# the Niederer 2011 slab (dx 0.5 mm at dt 0.05 in the default suite; finer levels under `slow`),
# the eikonal Land LV, and the same activation times on two ranks (label mpi).
heartemu_add_gtest(ep_test_eikonal SOURCES test_eikonal.cpp LINKS heartemu_ep LABELS unit)
heartemu_add_gtest(ep_verify_niederer SOURCES verify_niederer.cpp LINKS heartemu_ep LABELS verification TIMEOUT 1800)
heartemu_add_gtest(ep_verify_eikonal_lv SOURCES verify_eikonal_lv.cpp LINKS heartemu_ep LABELS verification)
heartemu_add_gtest(ep_verify_monodomain_variants SOURCES verify_monodomain_variants.cpp LINKS heartemu_ep
  LABELS verification)
heartemu_add_gtest(ep_test_ionic_field SOURCES test_ionic_field.cpp LINKS heartemu_ep LABELS unit)
# The partition test runs only on two ranks (a serial run would compare a run with itself).
add_executable(ep_test_mpi test_ep_mpi.cpp)
target_link_libraries(ep_test_mpi PRIVATE heartemu_ep GTest::gtest GTest::gtest_main)
target_compile_definitions(ep_test_mpi PRIVATE HEARTEMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME ep_mpi_2ranks
  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n 2 $<TARGET_FILE:ep_test_mpi>)
set_tests_properties(ep_mpi_2ranks PROPERTIES LABELS "mpi;verification" TIMEOUT 600 ENVIRONMENT
  "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
# Finer Niederer levels: dx 0.5 at dt 0.005, dx 0.2 at dt 0.01, dx 0.1 at dt 0.01 (label slow).
add_test(NAME ep_niederer_finer_levels
  COMMAND ep_verify_niederer --gtest_also_run_disabled_tests --gtest_filter=*DISABLED_*)
set_tests_properties(ep_niederer_finer_levels PROPERTIES LABELS "verification;slow" TIMEOUT 14400)
add_test(NAME ep_monodomain_variants_slow
  COMMAND ep_verify_monodomain_variants --gtest_also_run_disabled_tests --gtest_filter=*DISABLED_*)
set_tests_properties(ep_monodomain_variants_slow PROPERTIES LABELS "verification;slow" TIMEOUT 3600)
heartemu_add_gtest(ep_test_pictures SOURCES test_ep_pictures.cpp LINKS heartemu_ep LABELS unit)
heartemu_add_gtest(ep_verify_conduction_system SOURCES verify_conduction_system.cpp LINKS heartemu_ep
  LABELS verification)
if(TARGET heartemu)
  heartemu_add_gtest(ep_test_cli SOURCES test_ep_cli.cpp LINKS LABELS verification)
  target_compile_definitions(ep_test_cli PRIVATE HEARTEMU_EXE="$<TARGET_FILE:heartemu>")
  add_dependencies(ep_test_cli heartemu)
  # `mpirun -n 2 heartemu run`: rank 0 alone writes the output (launches mpiexec itself; label mpi).
  heartemu_add_gtest(ep_test_cli_mpi SOURCES test_ep_cli_mpi.cpp LINKS LABELS "mpi;verification")
  target_compile_definitions(ep_test_cli_mpi PRIVATE HEARTEMU_EXE="$<TARGET_FILE:heartemu>"
    HEARTEMU_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(ep_test_cli_mpi heartemu)
endif()
