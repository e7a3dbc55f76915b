cmake_minimum_required(VERSION 3.20)
project(pendular VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_library(pendular_warnings INTERFACE)
target_compile_options(pendular_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)

# Every dependency comes from Debian's packages (see README).
find_package(SUNDIALS 6 REQUIRED)
find_package(GSL REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of input files in reports
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)

# The revision in every output's metadata: the version header is rewritten at each build from
# `git describe` (cmake/git_revision.cmake), so a commit after configuring is not missed.
set(PENDULAR_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/pendular/version.hpp)
set(PENDULAR_REVISION_ARGS -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
    -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/src/version.hpp.in -DOUTPUT=${PENDULAR_VERSION_HEADER}
    -DPROJECT_VERSION=${PROJECT_VERSION} -DCMAKE_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}
    -DCMAKE_CXX_COMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${PENDULAR_REVISION_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_revision.cmake)
add_custom_target(pendular_revision
                  COMMAND ${CMAKE_COMMAND} ${PENDULAR_REVISION_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_revision.cmake
                  BYPRODUCTS ${PENDULAR_VERSION_HEADER}
                  COMMENT "pendular: the source revision")

# Instrumented builds, neither on by default nor in CI (README, "Sanitizers and fuzzing"):
# AddressSanitizer with UndefinedBehaviorSanitizer on everything (scripts/sanitize.sh), and the
# libFuzzer targets of the input readers, which need clang (scripts/fuzz.sh).
option(PENDULAR_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PENDULAR_FUZZ "Build the libFuzzer targets of the input readers (clang)" OFF)
if(PENDULAR_SANITIZE OR PENDULAR_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PENDULAR_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Sweeps across machines (README, "Sweeps across machines"): `table` and `sph-study` divided across
# the ranks of mpirun, with Debian's OpenMPI where it is found; without it the program is the same
# but for that.
option(PENDULAR_MPI "Divide table and sph-study across the ranks of mpirun, where MPI is found" ON)
set(PENDULAR_WITH_MPI OFF)
if(PENDULAR_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(PENDULAR_WITH_MPI ON)
  endif()
endif()
message(STATUS "pendular: built with MPI: ${PENDULAR_WITH_MPI}")

# Everything is position independent: the static layers go into the shared library
# (libpendular.so, api/) and the Python module (python/).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

# The layers, bottom up (README, "Layout"): the model, the integrators, the sweeps over St, the
# SPH film and the validation studies, and the command layer on top.
add_subdirectory(src)
add_subdirectory(reference)
add_subdirectory(dem)
add_subdirectory(sweep)
add_subdirectory(sph)
add_subdirectory(validation)
add_subdirectory(app)
add_subdirectory(api)
add_subdirectory(python)

# Declared before the tests: the PySPH peer test runs the SPH study built with the benchmarks.
option(PENDULAR_BUILD_BENCH "Build the Google Benchmark programs" ON)
if(PENDULAR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(PENDULAR_FUZZ)
  add_subdirectory(fuzz)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
