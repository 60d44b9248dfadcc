# SPDX-License-Identifier: MIT
# Finds Eigen, Boost, Thrust (CUDA's CCCL when nvcc is there, else Debian's libthrust-dev),
# Threads, OpenMP and CUDA. Sets ICEDEM_HAVE_OPENMP / ICEDEM_HAVE_CUDA.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
# std::thread in host-side set-up (engine/stability.hpp); needs -pthread before glibc 2.34.
find_package(Threads REQUIRED)

set(ICEDEM_HAVE_CUDA OFF)
if(ICEDEM_ENABLE_CUDA)
  include(CheckLanguage)
  if(NOT CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX} AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 90)  # H100/H200; override with -DCMAKE_CUDA_ARCHITECTURES
    endif()
    enable_language(CUDA)
    find_package(CUDAToolkit REQUIRED)
    set(ICEDEM_HAVE_CUDA ON)
  endif()
endif()

# Thrust is header-only; one INTERFACE target carries its include path. With CUDA, the toolkit's
# CCCL is used for host and device builds alike so that every backend sees the same Thrust.
add_library(icedem_thrust INTERFACE)
if(ICEDEM_HAVE_CUDA)
  set(_cccl "${CUDAToolkit_INCLUDE_DIRS}")
  if(EXISTS "${CUDAToolkit_INCLUDE_DIRS}/cccl/thrust")
    set(_cccl "${CUDAToolkit_INCLUDE_DIRS}/cccl")
  endif()
  target_include_directories(icedem_thrust SYSTEM INTERFACE $<BUILD_INTERFACE:${_cccl}>)
else()
  find_path(ICEDEM_THRUST_INCLUDE thrust/version.h PATHS /usr/include REQUIRED)
  target_include_directories(icedem_thrust SYSTEM INTERFACE $<BUILD_INTERFACE:${ICEDEM_THRUST_INCLUDE}>)
endif()
# Host translation units compile Thrust's "device" system as plain C++; code never relies on it
# (every algorithm receives an explicit execution policy), but the headers need one.
target_compile_definitions(icedem_thrust INTERFACE $<$<COMPILE_LANGUAGE:CXX>:THRUST_DEVICE_SYSTEM=THRUST_DEVICE_SYSTEM_CPP>)
set_target_properties(icedem_thrust PROPERTIES EXPORT_NAME thrust)

set(ICEDEM_HAVE_OPENMP OFF)
if(ICEDEM_ENABLE_OPENMP)
  find_package(OpenMP)
  if(OpenMP_CXX_FOUND)
    set(ICEDEM_HAVE_OPENMP ON)
  endif()
endif()
message(STATUS "icedem: OpenMP backend ${ICEDEM_HAVE_OPENMP}, CUDA backend ${ICEDEM_HAVE_CUDA}")
