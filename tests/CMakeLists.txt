find_package(Catch2 REQUIRED)
include(Catch)
add_executable(sphfsi_tests
  main.cpp
  unit/test_kernels.cpp
  unit/test_neighbors.cpp
  unit/test_sph_operators.cpp
  unit/test_integrators.cpp
  unit/test_solid.cpp
  unit/test_fsi.cpp
  validation/test_fluid_cases.cpp
  validation/test_solid_cases.cpp
  validation/test_every_case_runs.cpp
  validation/test_fsi_cases.cpp
)
target_link_libraries(sphfsi_tests PRIVATE sphfsi_lib Catch2::Catch2)
catch_discover_tests(sphfsi_tests PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")

# Command line and output files, checked from outside by Debian's Python (h5py, numpy).
find_program(SPHFSI_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME cli COMMAND ${SPHFSI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py $<TARGET_FILE:sphfsi>)
set_tests_properties(cli PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
# Checkpoints, --resume after SIGKILL and SIGINT, damaged checkpoints, a full disk, 1 vs 2 threads.
add_test(NAME restart COMMAND ${SPHFSI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_restart.py $<TARGET_FILE:sphfsi>)
