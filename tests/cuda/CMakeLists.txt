# SPDX-License-Identifier: MIT
# CUDA tests: compiled in CI when nvcc is present, run on a GPU machine (tools/gpu-check.sh).
# They are registered with the label "gpu" and skipped by ctest unless ICEDEM_RUN_GPU_TESTS=1.
add_executable(icedem_cuda_tests test_cuda_backend.cu $<TARGET_OBJECTS:icedem_doctest_main>)
target_include_directories(icedem_cuda_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(icedem_cuda_tests PRIVATE icedem::cuda doctest::doctest)
if(DEFINED ENV{ICEDEM_RUN_GPU_TESTS})
  add_test(NAME icedem_cuda_tests COMMAND icedem_cuda_tests --duration=true)
endif()

# The physics bodies on CUDA (issue 11, item 7): every file of physics/ compiled by nvcc against
# the Cuda backend through a generated one-line wrapper (a source file has one language in a
# directory, and the host targets compile these as C++), so the GPU meets the same references as
# Serial and Omp. Built on demand, not by `all`: about 30-90 s of nvcc per file on a 2-core host.
# tools/gpu-batch.sh builds and runs it on the GPU machine (job cuda-physics).
set(_cuda_physics_wrappers)
foreach(_src ${ICEDEM_PHYSICS_SOURCES})
  get_filename_component(_stem ${_src} NAME_WE)
  set(_wrapper ${CMAKE_CURRENT_BINARY_DIR}/physics/${_stem}.cu)
  file(CONFIGURE OUTPUT ${_wrapper} CONTENT "#include \"icedem/backends/cuda.hpp\"\n#include \"${_src}\"\n")
  list(APPEND _cuda_physics_wrappers ${_wrapper})
endforeach()
add_executable(icedem_cuda_physics EXCLUDE_FROM_ALL ${_cuda_physics_wrappers} $<TARGET_OBJECTS:icedem_doctest_main>)
target_include_directories(icedem_cuda_physics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(icedem_cuda_physics PRIVATE ICEDEM_TEST_BACKEND=::icedem::backends::Cuda)
target_link_libraries(icedem_cuda_physics PRIVATE icedem::cuda doctest::doctest)
