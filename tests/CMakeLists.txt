find_package(Catch2 REQUIRED)
include(Catch)
add_executable(sphfsi_tests
  main.cpp
  unit/test_kernels.cpp
)
target_link_libraries(sphfsi_tests PRIVATE sphfsi_lib Catch2::Catch2)
catch_discover_tests(sphfsi_tests)
