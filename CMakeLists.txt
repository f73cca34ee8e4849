cmake_minimum_required(VERSION 3.25)
project(phasespace VERSION 0.1.0 DESCRIPTION "Phase-space orbits of 1D mass-spring systems"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PHASESPACE_WERROR "Treat compiler warnings as errors" OFF)
option(PHASESPACE_NATIVE "Tune for this machine's CPU (-march=native)" ON)
option(PHASESPACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PHASESPACE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PHASESPACE_BUILD_BENCHMARKS "Build phasespace_bench (Google Benchmark)" ON)
option(PHASESPACE_FUZZ "Build only the libFuzzer targets of tests/fuzz and the layers they reach (clang)" OFF)

# Warnings and code generation shared by every phasespace target.
add_library(phasespace_options INTERFACE)
target_compile_options(phasespace_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor)
if(PHASESPACE_WERROR)
  target_compile_options(phasespace_options INTERFACE -Werror)
endif()
if(PHASESPACE_NATIVE)
  target_compile_options(phasespace_options INTERFACE -march=native)
endif()
# Floating-point results must not depend on how a loop was vectorised or on the thread count:
# no fused multiply-add contraction, no fast-math reassociation.
target_compile_options(phasespace_options INTERFACE -ffp-contract=off)
if(PHASESPACE_SANITIZE)
  target_compile_options(phasespace_options INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(phasespace_options INTERFACE -fsanitize=address,undefined)
  # Executables are not position independent here: the sanitizers' per-check data points at
  # file names, 1.3 million relocations the loader would apply at every start of every test
  # process (0.1 s each); a fixed address resolves them at link time.
  target_link_options(phasespace_options INTERFACE
                      $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
endif()
if(PHASESPACE_FUZZ)
  # Coverage for libFuzzer in every phasespace library; the fuzz executables link the fuzzer.
  target_compile_options(phasespace_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(phasespace_options INTERFACE -fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(NOT PHASESPACE_FUZZ)
  find_package(CLI11 2.1 REQUIRED)
endif()

include(src/core/embed.cmake)
add_subdirectory(src)
if(PHASESPACE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(PHASESPACE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(PHASESPACE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/benchmarks)
endif()
