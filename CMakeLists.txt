# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.24)
project(icedem VERSION 0.1.0 LANGUAGES CXX DESCRIPTION "Header-only discrete element engine for ice loads")

option(ICEDEM_ENABLE_OPENMP "Build the OpenMP host backend add-on" ON)
option(ICEDEM_ENABLE_CUDA "Build the CUDA backend when nvcc is found" ON)
option(ICEDEM_BUILD_TESTS "Build the doctest suite" ${PROJECT_IS_TOP_LEVEL})
option(ICEDEM_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(ICEDEM_BUILD_BENCH "Build the benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(ICEDEM_SANITIZE "Build the tests with AddressSanitizer and UBSan (tools/sanitize.sh)" OFF)
option(ICEDEM_BUILD_FUZZERS "Build the libFuzzer targets (clang; tools/fuzz.sh)" OFF)
option(ICEDEM_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(ICEDEM_NATIVE "Build this project's programs for the build machine's CPU (-march=native; results unchanged)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(IcedemDependencies)

add_library(icedem INTERFACE)
add_library(icedem::icedem ALIAS icedem)
target_compile_features(icedem INTERFACE cxx_std_20)
target_include_directories(icedem INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>)
target_link_libraries(icedem INTERFACE Eigen3::Eigen Boost::headers Threads::Threads icedem_thrust)
# Determinism (DESIGN.md sec. 5): no contraction of a * b + c into a fused multiply-add in host
# code. GCC contracts by default wherever the target has FMA (x86-64 with -march=native, every
# aarch64), and may do so differently in the Serial and the Omp instance of one functor; without
# it, builds for any CPU of one architecture give the same bits (IEEE operations only).
target_compile_options(icedem INTERFACE $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU,Clang,AppleClang>>:-ffp-contract=off>)

# Backend add-ons: the core carries none.
if(ICEDEM_HAVE_OPENMP)
  add_library(icedem_omp INTERFACE)
  add_library(icedem::omp ALIAS icedem_omp)
  set_target_properties(icedem_omp PROPERTIES EXPORT_NAME omp)
  target_link_libraries(icedem_omp INTERFACE icedem OpenMP::OpenMP_CXX)
  target_compile_definitions(icedem_omp INTERFACE ICEDEM_HAVE_OMP=1)
endif()
if(ICEDEM_HAVE_CUDA)
  add_library(icedem_cuda INTERFACE)
  add_library(icedem::cuda ALIAS icedem_cuda)
  set_target_properties(icedem_cuda PROPERTIES EXPORT_NAME cuda)
  target_link_libraries(icedem_cuda INTERFACE icedem CUDA::cudart)
  # -std=c++20 by hand: CMake before 3.26 knows no C++20 dialect flag for nvcc 13.
  target_compile_options(icedem_cuda INTERFACE $<$<COMPILE_LANGUAGE:CUDA>:-std=c++20 --expt-relaxed-constexpr --extended-lambda>)
  target_compile_definitions(icedem_cuda INTERFACE ICEDEM_HAVE_CUDA=1)
endif()

if(ICEDEM_NATIVE)
  # This project's tests, examples and benchmarks only (not the exported targets). With
  # -ffp-contract=off the bits are those of the portable build; the bonded block of
  # bench/peer_bonded_block.cpp steps 17 % faster on the 2-core EPYC host (AVX-512), the granular
  # settle no faster (bench/NOTES.md).
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()
if(ICEDEM_SANITIZE)
  # Every target of this build (tools/sanitize.sh, clang): out-of-bounds, use-after-free and
  # undefined behaviour stop the test with a report; Thrust's own headers are exempt from UBSan
  # (tests/sanitizer-ignore.txt says why).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ICEDEM_SANITIZE needs clang (-fsanitize-ignorelist): configure with CMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/tests/sanitizer-ignore.txt)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ICEDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ICEDEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ICEDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ICEDEM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(ICEDEM_INSTALL)
  include(IcedemInstall)
endif()
