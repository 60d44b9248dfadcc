# SPDX-License-Identifier: MIT
# unit/     : host-only tests (formulas, geometry, io) in one executable.
# physics/  : backend-generic tests, compiled once per enabled host backend (ICEDEM_TEST_BACKEND).
# cuda/     : CUDA-only tests, added only when CUDA is on (they run on a GPU machine, not in CI).
find_package(doctest REQUIRED)

add_library(icedem_doctest_main OBJECT support/doctest_main.cpp)
target_link_libraries(icedem_doctest_main PUBLIC doctest::doctest)

function(icedem_add_test_exe name)
  cmake_parse_arguments(T "" "BACKEND" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:icedem_doctest_main>)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE icedem::icedem doctest::doctest ${T_LIBS})
  target_compile_options(${name} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>)
  if(T_BACKEND)
    target_compile_definitions(${name} PRIVATE ICEDEM_TEST_BACKEND=${T_BACKEND})
  endif()
  add_test(NAME ${name} COMMAND ${name} --duration=true)
  set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

file(GLOB ICEDEM_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
file(GLOB ICEDEM_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/physics/*.cpp)

icedem_add_test_exe(icedem_unit SOURCES ${ICEDEM_UNIT_SOURCES})
icedem_add_test_exe(icedem_physics_serial SOURCES ${ICEDEM_PHYSICS_SOURCES}
                    BACKEND ::icedem::backends::Serial)
if(ICEDEM_HAVE_OPENMP)
  # The OpenMP build runs the tests whose passes have parallel structure worth checking (pair
  # and bond rows, wall rows, reductions, rebuilds) and the bit-for-bit comparison with Serial;
  # every physics test on Omp doubles CI's compile time for the same functors.
  set(ICEDEM_OMP_PHYSICS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_determinism.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_neighbor.cpp ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_walls.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_water.cpp ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_floating_sheet.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_reservoir.cpp ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_ship_level_ice.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_shape_seam.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_polyhedron_shape.cpp)
  icedem_add_test_exe(icedem_physics_omp SOURCES ${ICEDEM_OMP_PHYSICS_SOURCES}
                      BACKEND ::icedem::backends::Omp LIBS icedem::omp)
  # Small test systems spend their time in OpenMP barriers; spinning threads on a loaded
  # 2-core machine make them crawl (measured 40x), sleeping ones do not.
  set_tests_properties(icedem_physics_omp PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
  target_link_libraries(icedem_unit PRIVATE icedem::omp)
endif()

if(ICEDEM_SANITIZE)
  # tools/sanitize.sh: the unit tests and these physics files under AddressSanitizer and UBSan
  # (the whole physics suite would take CI's budget several times over at sanitizer speed).
  icedem_add_test_exe(icedem_physics_sanitize BACKEND ::icedem::backends::Serial
                      SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_determinism.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_walls.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_water.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_parallel_bond.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/physics/test_checkpoint_trust.cpp)
endif()

if(ICEDEM_HAVE_CUDA)
  add_subdirectory(cuda)
endif()
add_subdirectory(packaging)
