find_package(Catch2 REQUIRED)
include(Catch)
add_executable(sphfsi_tests
  main.cpp
  unit/test_kernels.cpp
  unit/test_neighbors.cpp
  unit/test_sph_operators.cpp
  unit/test_integrators.cpp
  validation/test_fluid_cases.cpp
)
target_link_libraries(sphfsi_tests PRIVATE sphfsi_lib Catch2::Catch2)
catch_discover_tests(sphfsi_tests PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
