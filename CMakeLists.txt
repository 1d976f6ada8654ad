# ringpatch — top-level build. One library (ringpatch::ringpatch), one executable (ringpatch),
# tests under ctest labels unit/physics/mpi/regression/validation, kernel benchmarks; the
# install rules (cmake/install.cmake) give outside projects a CMake package and ringpatch.pc.
cmake_minimum_required(VERSION 3.25)
project(ringpatch VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(RINGPATCH_WERROR "Treat compiler warnings as errors" OFF)
option(RINGPATCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RINGPATCH_BUILD_TESTS "Build the test suite" ON)
option(RINGPATCH_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)
# The gravity kernels are vector loops; -march=native lets them use AVX2/AVX-512 (about 2-3x).
# Turn off for a binary that must run on older processors than the build machine.
option(RINGPATCH_NATIVE "Optimise for the build machine's processor (-march=native)" ON)

# --- dependencies (Debian 12 packages, installed by scripts/setup.sh) ---
set(HDF5_PREFER_PARALLEL TRUE)
find_package(MPI 3.1 REQUIRED COMPONENTS C)
find_package(HDF5 1.10 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "ringpatch needs parallel HDF5 (Debian: libhdf5-openmpi-dev)")
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL 2.7 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(tomlplusplus 3.3 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
if(RINGPATCH_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(RINGPATCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# --- common compile options ---
add_library(ringpatch_options INTERFACE)
target_compile_options(ringpatch_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${RINGPATCH_WERROR}>:-Werror>
  # sqrt may then be vectorised; ringpatch never reads errno.
  -fno-math-errno $<$<BOOL:${RINGPATCH_NATIVE}>:-march=native>
  # GCC 12 reports false -Wrestrict positives inside libstdc++ string concatenation at -O3 (GCC PR 105329).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
if(RINGPATCH_SANITIZE)
  # -O1: the sanitizers' usual level; Eigen at -O0 makes the physics tests ~100x slower. GCC 12
  # then reports false maybe-uninitialized warnings inside libstdc++'s <regex> under ASan.
  target_compile_options(ringpatch_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined -O1 -Wno-maybe-uninitialized)
  target_link_options(ringpatch_options INTERFACE -fsanitize=address,undefined)
endif()

# Provenance recorded in every output file (/Code).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE RINGPATCH_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT RINGPATCH_GIT_REVISION)
  set(RINGPATCH_GIT_REVISION "unknown")
endif()
configure_file(src/core/build_info.cpp.in ${CMAKE_BINARY_DIR}/generated/build_info.cpp @ONLY)

include(GNUInstallDirs)
add_subdirectory(src)
add_subdirectory(apps)
include(cmake/install.cmake)
if(RINGPATCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
