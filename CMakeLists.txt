cmake_minimum_required(VERSION 3.25)
project(sphfsi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(SPHFSI_NATIVE "Optimise for the build machine's processor (-march=native)" OFF)
option(SPHFSI_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SPHFSI_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPHFSI_FUZZ "Also build the libFuzzer target fuzz_case_input (needs clang)" OFF)

find_package(OpenMP REQUIRED COMPONENTS CXX)
# The OpenMP runtime: LLVM's (libomp) where GCC compiles and it is installed (scripts/setup
# installs it), else the compiler's own. libomp implements GCC's OpenMP ABI (its package ships a
# libgomp.so alias for that). GCC's libgomp ends every barrier with a futex wake-up, a system
# call of 1-2 us on our VMs, which the small scenes pay 10-20 times an evaluation; libomp's
# barriers stay in user space (docs/performance.md, seventeenth round).
option(SPHFSI_LLVM_OPENMP "Link LLVM's OpenMP runtime (libomp) in place of GCC's libgomp" ON)
add_library(sphfsi_openmp INTERFACE)
if(SPHFSI_LLVM_OPENMP AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  file(GLOB llvm_library_dirs /usr/lib/llvm-*/lib)
  find_library(LLVM_OPENMP_LIBRARY NAMES omp HINTS ${llvm_library_dirs})
endif()
if(LLVM_OPENMP_LIBRARY)
  find_package(Threads REQUIRED)
  target_compile_options(sphfsi_openmp INTERFACE $<$<COMPILE_LANGUAGE:CXX>:${OpenMP_CXX_FLAGS}>)
  target_link_libraries(sphfsi_openmp INTERFACE ${LLVM_OPENMP_LIBRARY} Threads::Threads)
  set(SPHFSI_OPENMP_RUNTIME "omp")
else()
  target_link_libraries(sphfsi_openmp INTERFACE OpenMP::OpenMP_CXX)
  list(GET OpenMP_CXX_LIB_NAMES 0 SPHFSI_OPENMP_RUNTIME)  # gomp with GCC, omp with Clang
endif()
message(STATUS "OpenMP runtime: lib${SPHFSI_OPENMP_RUNTIME}")
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(sphfsi_warnings INTERFACE)
target_compile_options(sphfsi_warnings INTERFACE -Wall -Wextra -Wpedantic
  # sqrt without the errno branch; IEEE results are unchanged.
  -fno-math-errno)
if(SPHFSI_NATIVE)
  target_compile_options(sphfsi_warnings INTERFACE -march=native)
endif()
if(SPHFSI_SANITIZE)
  # -O2 (Eigen's small matrices inlined): at -O1 the solid cases ran 25-50 times slower than
  # the Release build.
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g")
  set(sphfsi_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_compile_options(sphfsi_warnings INTERFACE ${sphfsi_sanitizers})
  target_link_options(sphfsi_warnings INTERFACE ${sphfsi_sanitizers})
endif()

# The solver library: everything but main(); the executable and the tests link it.
add_library(sphfsi_lib STATIC
  # The two longest units first, so the build overlaps them with the rest.
  rhs/sph_rhs_2d.cpp
  rhs/sph_rhs_3d.cpp
  rhs/implicit_barrier.cpp
  src/scene/parameters.cpp
  src/io/hdf5_frames.cpp
  src/io/checkpoint.cpp
  src/io/probes_csv.cpp
  src/io/run_record.cpp
  src/io/case_file.cpp
  src/io/reference_data.cpp
  integrators/predictor_corrector.cpp
  integrators/symplectic.cpp
  integrators/arkode_erk.cpp
  integrators/low_storage_tables.cpp
  integrators/arkode_mri.cpp
  integrators/arkode_imex.cpp
  integrators/threaded_nvector.cpp
  integrators/integrator_factory.cpp
  integrators/integrator_state.cpp
  cases/registry.cpp
  cases/common.cpp
  cases/user_probes.cpp
  cases/hydrostatic_tank.cpp
  cases/dam_break.cpp
  cases/gate_flow.cpp
  cases/solid_common.cpp
  cases/plate.cpp
  cases/oscillating_plate.cpp
  cases/plate_under_load.cpp
  cases/elastic_gate.cpp
  app/run_settings.cpp
  app/runner.cpp
  app/sweep.cpp
  app/runner_2d.cpp
  app/runner_3d.cpp
)
target_include_directories(sphfsi_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sphfsi_lib PUBLIC
  SPHFSI_VERSION="${PROJECT_VERSION}"
  SPHFSI_OPENMP_RUNTIME="lib${SPHFSI_OPENMP_RUNTIME}"
  SPHFSI_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sphfsi_lib
  PUBLIC Eigen3::Eigen sphfsi_openmp nlohmann_json::nlohmann_json sphfsi_warnings
         SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
         tomlplusplus::tomlplusplus
  PRIVATE ${HDF5_C_LIBRARIES})
target_include_directories(sphfsi_lib PRIVATE ${HDF5_C_INCLUDE_DIRS})

add_executable(sphfsi app/main.cpp)
target_link_libraries(sphfsi PRIVATE sphfsi_lib CLI11::CLI11)

# The pair loop's cost in ordered and disordered states (docs/performance.md); built with the rest
# so it keeps compiling.
add_executable(pair_cost benchmarks/pair_cost.cpp)
target_link_libraries(pair_cost PRIVATE sphfsi_lib CLI11::CLI11)
# Each OpenMP region's wall time against its threads' work, loaded into a run by
# benchmarks/omp_regions.py (LD_PRELOAD; it wraps GCC's OpenMP entry point, which either runtime
# implements).
add_library(omp_regions MODULE benchmarks/omp_regions.cpp)
target_link_libraries(omp_regions PRIVATE sphfsi_openmp ${CMAKE_DL_LIBS})

if(SPHFSI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
