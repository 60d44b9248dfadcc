# SPDX-License-Identifier: MIT
# Packaging tests: a consumer project builds against icedem through find_package (after an
# install into the build tree) and through add_subdirectory.
set(_consumer ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
add_test(NAME packaging_install
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_prefix})
add_test(NAME packaging_find_package
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${_consumer} ${CMAKE_CURRENT_BINARY_DIR}/find_package
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${_prefix} -DICEDEM_CONSUMER_MODE=find_package -DICEDEM_ENABLE_CUDA=OFF
                 --test-command consumer)
set_tests_properties(packaging_find_package PROPERTIES DEPENDS packaging_install)
add_test(NAME packaging_add_subdirectory
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${_consumer} ${CMAKE_CURRENT_BINARY_DIR}/add_subdirectory
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DICEDEM_CONSUMER_MODE=add_subdirectory -DICEDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                                 -DICEDEM_ENABLE_CUDA=OFF
                 --test-command consumer)

# The house of docs/architecture.md: no header includes across a never; and the check refuses
# a tree that does (a core header including the engine).
add_test(NAME packaging_layers
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/include -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
add_test(NAME packaging_layers_refuse_violation
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layer_violation -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(packaging_layers_refuse_violation PROPERTIES WILL_FAIL TRUE)

# The layout of .clang-format (STYLE.md): every C++ file of the tree as clang-format 14 (Debian
# 12's, installed by tools/install-deps.sh) writes it. Another version formats some constructs
# differently, so the check runs only with 14.
find_program(ICEDEM_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(ICEDEM_CLANG_FORMAT)
  execute_process(COMMAND ${ICEDEM_CLANG_FORMAT} --version OUTPUT_VARIABLE _clang_format_version ERROR_QUIET)
  if(_clang_format_version MATCHES "version 14\\.")
    file(GLOB_RECURSE _formatted CONFIGURE_DEPENDS
         ${PROJECT_SOURCE_DIR}/include/*.hpp
         ${PROJECT_SOURCE_DIR}/examples/*.hpp ${PROJECT_SOURCE_DIR}/examples/*.cpp ${PROJECT_SOURCE_DIR}/examples/*.cu
         ${PROJECT_SOURCE_DIR}/bench/*.hpp ${PROJECT_SOURCE_DIR}/bench/*.cpp ${PROJECT_SOURCE_DIR}/bench/*.cu
         ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.cu)
    add_test(NAME format_check COMMAND ${ICEDEM_CLANG_FORMAT} --dry-run --Werror --style=file ${_formatted})
    set_tests_properties(format_check PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  else()
    message(STATUS "icedem: format_check needs clang-format 14 (found ${ICEDEM_CLANG_FORMAT}); not added")
  endif()
endif()
