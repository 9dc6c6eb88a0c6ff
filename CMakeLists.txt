cmake_minimum_required(VERSION 3.25)
project(flatchute LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -ffp-contract=off: no fused multiply-add, so the bytes do not depend on the machine's FMA.
# No -march=native and no -ffast-math: results must be the same on every x86-64.
# -fno-trapping-math and -fno-math-errno only let the compiler turn branches into selects and inline
# sqrt (nothing here reads the FP exception flags or errno); no result changes. AVX2, or AVX-512
# (F, VL, DQ, BW: 32 vector registers and masks, so the contact law's lanes spill less), when the
# building machine has it, widens the vectorised loops; vector lanes do the same IEEE-754 operations
# as scalar code (no FMA, which neither option enables; no reassociation), so the bytes are those of
# the baseline x86-64 build (docs/performance.md says how this was checked).
set(CMAKE_CXX_FLAGS_RELEASE "-O3")
set(FLATCHUTE_CXX_OPTIONS -Wall -Wextra -Wpedantic -ffp-contract=off -fno-trapping-math -fno-math-errno)
include(CheckCXXSourceRuns)
set(CMAKE_REQUIRED_FLAGS -mavx2)
check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") ? 0 : 1; }" FLATCHUTE_HOST_HAS_AVX2)
unset(CMAKE_REQUIRED_FLAGS)
option(FLATCHUTE_AVX2 "compile with -mavx2 (default: when the building machine has AVX2)" ${FLATCHUTE_HOST_HAS_AVX2})
set(FLATCHUTE_AVX512_FLAGS -mavx512f -mavx512vl -mavx512dq -mavx512bw)
set(CMAKE_REQUIRED_FLAGS ${FLATCHUTE_AVX512_FLAGS})
check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx512f\") && __builtin_cpu_supports(\"avx512vl\") &&
                                   __builtin_cpu_supports(\"avx512dq\") && __builtin_cpu_supports(\"avx512bw\") ? 0 : 1; }"
                      FLATCHUTE_HOST_HAS_AVX512)
unset(CMAKE_REQUIRED_FLAGS)
option(FLATCHUTE_AVX512 "compile with AVX-512 F/VL/DQ/BW (default: when the building machine has them)"
       ${FLATCHUTE_HOST_HAS_AVX512})
if(FLATCHUTE_AVX512)
  list(APPEND FLATCHUTE_CXX_OPTIONS ${FLATCHUTE_AVX512_FLAGS})
elseif(FLATCHUTE_AVX2)
  list(APPEND FLATCHUTE_CXX_OPTIONS -mavx2)
endif()
add_compile_options(${FLATCHUTE_CXX_OPTIONS})
# Eigen holds 3-vectors only: its own SIMD code buys nothing there, and with AVX-512 it would insist on
# FMA (a different rounding). Scalar Eigen code, vectorised by the compiler like ours, keeps the bytes.
add_compile_definitions(EIGEN_DONT_VECTORIZE)
list(JOIN FLATCHUTE_CXX_OPTIONS " " FLATCHUTE_CXX_OPTIONS_TEXT)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# HDF5 linked statically: Debian's shared libhdf5 pulls in libcurl and its TLS/Kerberos stack (for
# the S3 driver, unused here), ≈ 7 MB of resident memory in every process; the static archive links
# only what is called, and --as-needed drops the shared libraries nothing references.
set(HDF5_USE_STATIC_LIBRARIES ON)
find_package(HDF5 REQUIRED COMPONENTS C)
add_link_options(-Wl,--as-needed)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
find_package(NLopt REQUIRED)
find_package(fmt REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# The code version (git commit + dirty flag) is regenerated at every build, so
# every output file names the code that made it.
add_custom_target(flatchute_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/version.cpp
          "-DFLAGS=${CMAKE_CXX_FLAGS_RELEASE} ${FLATCHUTE_CXX_OPTIONS_TEXT}"
          -DCOMPILER=${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/version.cpp
  COMMENT "Stamping code version")

add_subdirectory(sim)
add_subdirectory(analysis)
# The integration pass alone, timed (docs/performance.md, "The integration pass alone").
add_executable(flatchute-integration-probe pipeline/bench/integration_probe.cpp)
target_link_libraries(flatchute-integration-probe PRIVATE flatchute_sim)
add_executable(flatchute-host-gaps pipeline/bench/host_gaps.cpp)
# One thread's memory bandwidth by working-set size (docs/performance.md, "How far from the memory's limit").
add_executable(flatchute-stream-probe pipeline/bench/stream_probe.cpp)
find_package(Threads REQUIRED)
target_link_libraries(flatchute-host-gaps PRIVATE Threads::Threads)

enable_testing()
add_subdirectory(tests)
