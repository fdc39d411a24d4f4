cmake_minimum_required(VERSION 3.25)
project(railcosim VERSION 0.1.0 LANGUAGES CXX)

# railcosim: discrete-event co-simulator of high-speed-train consensus control over GSM-R/RBC.
# Libraries, one per folder, dependencies pointing one way:
#   railcosim_core <- railcosim_net <- railcosim_trains <- railcosim_synthesis <- railcosim_scenarios
#   <- railcosim_outputs <- railcosim_campaigns <- tools (railcosim, benches)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RAILCOSIM_WERROR "Treat compiler warnings as errors" OFF)
option(RAILCOSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RAILCOSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RAILCOSIM_BUILD_BENCH "Build the benchmarks in tools/bench" ON)
# libFuzzer targets (test/fuzz/, CMake preset `fuzz`, tools/fuzz.sh): needs clang. Builds only the
# libraries the targets use (core .. outputs), instrumented for libFuzzer, ASan and UBSan.
option(RAILCOSIM_FUZZ "Build the libFuzzer targets in test/fuzz (clang only)" OFF)

# No fused multiply-add contraction anywhere: the outputs are pinned bit for bit (golden hashes),
# and trains/amets.h's quiet-first decision equals the full evaluation of eq. (12) only if every
# expression is evaluated as written. GCC contracts by default where the target has FMA (aarch64,
# -march=native); x86-64's baseline has no FMA, so there this changes no instruction.
add_compile_options(-ffp-contract=off)

add_library(railcosim_warnings INTERFACE)
target_compile_options(railcosim_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${RAILCOSIM_WERROR}>:-Werror>)
if(RAILCOSIM_SANITIZE)
  target_compile_options(railcosim_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(railcosim_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(RAILCOSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RAILCOSIM_FUZZ needs clang++ (libFuzzer): cmake --preset fuzz")
  endif()
  # Every library is instrumented (coverage for libFuzzer, ASan, UBSan that aborts); the fuzz
  # targets add -fsanitize=fuzzer at link time (test/fuzz/CMakeLists.txt).
  target_compile_options(railcosim_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(railcosim_warnings INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
if(NOT RAILCOSIM_FUZZ)
  find_package(CLI11 REQUIRED)
endif()
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
if(NOT RAILCOSIM_FUZZ)
  find_package(SQLite3 REQUIRED)
  # MPI is optional: without it `railcosim campaign --mpi` says it was built without MPI.
  find_package(MPI COMPONENTS CXX)
endif()
include(cmake/FindCSDP.cmake)
include(cmake/StaticDependencies.cmake)
# ns-3 is optional: only the comparison benchmark and the link-model validation use it.
include(cmake/FindNS3.cmake)

add_subdirectory(core)
add_subdirectory(net)
add_subdirectory(trains)
add_subdirectory(synthesis)
add_subdirectory(scenarios)
add_subdirectory(outputs)
if(RAILCOSIM_FUZZ)
  add_subdirectory(test/fuzz)
  return()  # the fuzz build is the libraries up to outputs and the fuzz targets only
endif()
add_subdirectory(campaigns)
add_subdirectory(live)
add_subdirectory(tools)
if(RAILCOSIM_SANITIZE)
  # The libraries at -O1, as AddressSanitizer's documentation advises for speed: at Debug's -O0 the
  # tests that run simulations took 40-80 times as long as in Release, and the sanitizer suite most
  # of CI's time (926 s; 251 s with everything at -O1, whose build took 22 min instead of 13). The
  # tests and tools, half the build and little of the run time, stay at -O0 (344 s, a 16.6-min
  # build). Debug's assertions
  # stay. GCC 12 warns maybe-uninitialized falsely under ASan at -O1 (inside <regex>,
  # <functional>); that warning stays an error in the Release build.
  foreach(_lib core net trains synthesis scenarios outputs campaigns live)
    target_compile_options(railcosim_${_lib} PRIVATE -O1 -Wno-maybe-uninitialized)
  endforeach()
endif()

if(RAILCOSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(test)
endif()
