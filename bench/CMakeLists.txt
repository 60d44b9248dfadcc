# SPDX-License-Identifier: MIT
# Benchmarks: results go to bench/RESULTS.md (date, machine, commit, command).
# A host benchmark NAME from NAME.cpp, on Serial and, with OpenMP, on Omp too.
function(icedem_add_host_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE icedem::icedem)
  if(ICEDEM_HAVE_OPENMP)
    target_link_libraries(${name} PRIVATE icedem::omp)
  endif()
endfunction()
# A CUDA benchmark NAME from NAME.cu, where nvcc was found.
function(icedem_add_cuda_bench name)
  if(ICEDEM_HAVE_CUDA)
    add_executable(${name} ${name}.cu)
    target_link_libraries(${name} PRIVATE icedem::cuda)
  endif()
endfunction()

icedem_add_host_bench(bonded_slab_host)
icedem_add_cuda_bench(bonded_slab_cuda)
# Broken ice: a floating field of colliding floes (dilated polyhedra), 1e4 floes upward.
icedem_add_host_bench(floe_field_host)
icedem_add_cuda_bench(floe_field_cuda)
# Peer comparison, problem B (bonded FCC block in compression; shared/peers): Serial and, with OpenMP, Omp.
icedem_add_host_bench(peer_bonded_block)
# Peer comparison, problem A (granular Hertz-Mindlin settle; shared/peers): Serial and, with OpenMP, Omp.
icedem_add_host_bench(peer_granular)
if(ICEDEM_BUILD_TESTS)
  # Only that it works: the 1e4-element slab, 5 steps, a row with the floor probe's columns.
  add_test(NAME bench_bonded_slab_smoke COMMAND bonded_slab_host 10000 5)
  set_tests_properties(bench_bonded_slab_smoke PROPERTIES PASS_REGULAR_EXPRESSION
    "serial +9483 +50750 +0 +5 +[0-9.]+ +[0-9.e+]+ +[0-9]+ +[0-9]+ +[0-9.]+ +[0-9.e+]+ +[0-9]+ +[0-9.]+ +0\\.[0-9]+\n")
  # Only that it works (a benchmark, not a timed test): 100 floes, 20 steps, each backend's row
  # with floes touching and no core through another ("ok"), none "BAD" (the exit code is not read).
  add_test(NAME bench_floe_field_smoke COMMAND floe_field_host 100 20 100)
  set_tests_properties(bench_floe_field_smoke PROPERTIES
    PASS_REGULAR_EXPRESSION "\nserial +100 +20 +[0-9.]+ +[0-9.]+ +[0-9.e+]+ +[0-9.]+ +[0-9.]+ .* ok\n"
    FAIL_REGULAR_EXPRESSION "BAD" ENVIRONMENT "OMP_NUM_THREADS=2")
  # Only that it works (a benchmark, not a timed test): N = 500, 50 steps, one sane RESULT line.
  set(_peer_a_line "RESULT peer=icedem problem=granular backend=%s N=500 threads=[0-9]+ steps=50 .*particle_steps_per_s=[0-9.]+e\\+[0-9]+ .*contacts_per_sphere=[0-9.]+ .*ke_J=[0-9.e+-]+")
  string(REPLACE "%s" "serial" _peer_a_serial "${_peer_a_line}")
  add_test(NAME bench_peer_granular_smoke COMMAND peer_granular 500 50 serial)
  set_tests_properties(bench_peer_granular_smoke PROPERTIES PASS_REGULAR_EXPRESSION "${_peer_a_serial}")
  if(ICEDEM_HAVE_OPENMP)
    string(REPLACE "%s" "omp" _peer_a_omp "${_peer_a_line}")
    add_test(NAME bench_peer_granular_smoke_omp COMMAND peer_granular 500 50 omp)
    set_tests_properties(bench_peer_granular_smoke_omp PROPERTIES PASS_REGULAR_EXPRESSION "${_peer_a_omp}"
                                                                  ENVIRONMENT "OMP_NUM_THREADS=2")
  endif()
  # The port of gen.granular(): its last sphere at N = 500, gen.py's doubles to 17 digits.
  add_test(NAME bench_peer_granular_initial_state COMMAND peer_granular --dump 500)
  set_tests_properties(bench_peer_granular_initial_state PROPERTIES PASS_REGULAR_EXPRESSION
    "\n0.095983443015750292 0.09595033369251782 0.045449999999999997 -0.042615887861807158 0.014138684416628633 0.024505379469326322\n")
  # Against gen.py itself where the peers' folder and Python are there.
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(_peer_gen "${PROJECT_SOURCE_DIR}/../shared/peers/common/gen.py")
  if(Python3_Interpreter_FOUND AND EXISTS "${_peer_gen}")
    add_test(NAME bench_peer_granular_matches_gen_py
             COMMAND ${PROJECT_SOURCE_DIR}/bench/peer/check_gen_a.sh $<TARGET_FILE:peer_granular> ${_peer_gen} 500 4000)
  endif()
endif()
