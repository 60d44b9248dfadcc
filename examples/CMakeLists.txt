# SPDX-License-Identifier: MIT
# One thin program per test geometry; each is also a short ctest smoke run.
function(icedem_add_example name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE icedem::icedem)
  if(ICEDEM_HAVE_OPENMP)
    target_link_libraries(${name} PRIVATE icedem::omp)
  endif()
endfunction()

icedem_add_example(level_ice_cone level_ice_cone/main.cpp)
if(ICEDEM_BUILD_TESTS)
  # Smoke run: a small, short case must break bonds and load the cone (exit code 0).
  add_test(NAME example_level_ice_cone_smoke
           COMMAND level_ice_cone t_end=0.3 ramp_time=0.1 sheet_length=0.6 sheet_width=0.5 diameter=0.25 neck_diameter=0.12
                   frame_every=0.15 output_dir=${CMAKE_CURRENT_BINARY_DIR}/smoke_cone)
  set_tests_properties(example_level_ice_cone_smoke PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
  # Kill soak (tools/soak.sh): runs and resumes of a small case killed at random moments end
  # with the uncut run's records, byte for byte.
  add_test(NAME soak_kill_resume COMMAND ${PROJECT_SOURCE_DIR}/tools/soak.sh $<TARGET_FILE:level_ice_cone> 2
                                         ${CMAKE_CURRENT_BINARY_DIR}/soak)
  # Hostile inputs (tools/hostile-inputs.sh): nine of its cases, one or two a class, each refused
  # clearly, in a few seconds (the whole sweep and its tables: docs/reliability/hostile-inputs.md).
  set(hostile_smoke_cases
      "blow-up:dt = 3 x critical"
      "stale:resume with another drift_speed"
      "contents:one bit flipped in the positions"
      "validation:structure_friction=0\\.6 .*"
      "validation:--config a folder"
      "validation:hull\\.stl a named pipe"
      "output:output_dir inside a regular file"
      "parameters:cone:thickness=nan"
      "parameters:ship:hull\\.draft=below")
  list(JOIN hostile_smoke_cases "|" hostile_smoke_re)
  add_test(NAME hostile_inputs_smoke COMMAND ${PROJECT_SOURCE_DIR}/tools/hostile-inputs.sh ${PROJECT_BINARY_DIR}
                                             ${CMAKE_CURRENT_BINARY_DIR}/hostile)
  set_tests_properties(hostile_inputs_smoke PROPERTIES ENVIRONMENT
                       "OMP_WAIT_POLICY=passive;ICEDEM_HOSTILE_SOAK=0;ICEDEM_HOSTILE_ONLY=^(${hostile_smoke_re})$")
  add_test(NAME example_level_ice_cone_refuses_bad_input COMMAND level_ice_cone thickness=-1)
  set_tests_properties(example_level_ice_cone_refuses_bad_input PROPERTIES WILL_FAIL TRUE)
endif()
if(ICEDEM_HAVE_CUDA)
  add_executable(level_ice_cone_cuda level_ice_cone/main_cuda.cu)
  target_link_libraries(level_ice_cone_cuda PRIVATE icedem::cuda)
endif()

# Ship in level ice (issue 12): resistance against travelled distance, Lindqvist and Riska.
icedem_add_example(ship_level_ice ship_level_ice/main.cpp)
if(ICEDEM_BUILD_TESTS)
  add_test(NAME example_ship_level_ice_refuses_bad_input COMMAND ship_level_ice hull.draft=0.5)
  set_tests_properties(example_ship_level_ice_refuses_bad_input PROPERTIES WILL_FAIL TRUE)
endif()
# Where the intact ice lies against the hull (docs/ship-level/README.md: the first spike).
icedem_add_example(ship_level_ice_gap ship_level_ice/gap.cpp)
if(ICEDEM_BUILD_TESTS)
  add_test(NAME example_ship_level_ice_gap_refuses_bad_input COMMAND ship_level_ice_gap hull.draft=0.5)
  set_tests_properties(example_ship_level_ice_gap_refuses_bad_input PROPERTIES WILL_FAIL TRUE)
endif()
icedem_add_example(ship_level_ice_study ship_level_ice_study/main.cpp)
if(ICEDEM_BUILD_TESTS)
  # Smoke run of CI size: 2 thicknesses x 2 speeds of the CI transit's hull and field (about a
  # minute on 2 cores); every run must break bonds and meet a positive resistance (exit code 0).
  add_test(NAME example_ship_level_ice_study_smoke
           COMMAND ship_level_ice_study thicknesses=0.11,0.13 speeds=0.5,1 ship.thickness=0.11 ship.field_length=0.4
                   ship.field_width=0.5 ship.hull.length=1 ship.hull.beam=0.2 ship.hull.draft=0.1 ship.hull.depth=0.2
                   ship.hull.bow_length=0.2 ship.hull.parallel_length=0.5 ship.hull.bow_segments=6 ship.gap=0.02
                   ship.ramp_time=0.05 output_dir=${CMAKE_CURRENT_BINARY_DIR}/smoke_ship_study)
  set_tests_properties(example_ship_level_ice_study_smoke PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
endif()
if(ICEDEM_HAVE_CUDA)
  add_executable(ship_level_ice_cuda ship_level_ice/main_cuda.cu)
  target_link_libraries(ship_level_ice_cuda PRIVATE icedem::cuda)
  add_executable(ship_level_ice_study_cuda ship_level_ice_study/main_cuda.cu)
  target_link_libraries(ship_level_ice_study_cuda PRIVATE icedem::cuda)
endif()

# Virtual ice laboratory (issue 3): compression, bending, the size-effect study, calibration.
icedem_add_example(uniaxial_compression uniaxial_compression/main.cpp)
icedem_add_example(three_point_bending three_point_bending/main.cpp)
icedem_add_example(floating_strip floating_strip/main.cpp)
icedem_add_example(size_effect_study size_effect_study/main.cpp)
icedem_add_example(ice_calibration ice_calibration/main.cpp)
if(ICEDEM_HAVE_CUDA)
  # The large specimens (D/L <= 0.1) on the GPU.
  add_executable(size_effect_study_cuda size_effect_study/main_cuda.cu)
  target_link_libraries(size_effect_study_cuda PRIVATE icedem::cuda)
endif()
if(ICEDEM_BUILD_TESTS)
  # Smoke runs of CI size (a few seconds each): the specimen fails and the run is quasi-static.
  add_test(NAME example_uniaxial_compression_smoke
           COMMAND uniaxial_compression diameter=0.0175 output_dir=${CMAKE_CURRENT_BINARY_DIR}/smoke_compression)
  add_test(NAME example_three_point_bending_smoke
           COMMAND three_point_bending diameter=0.0125 rate_check=false
                   output_dir=${CMAKE_CURRENT_BINARY_DIR}/smoke_bending)
  add_test(NAME example_size_effect_study_quick
           COMMAND size_effect_study --quick bending_d_over_l=0.5,0.4,0.3333333333
                   output_dir=${CMAKE_CURRENT_BINARY_DIR}/smoke_size_effect)
  add_test(NAME example_uniaxial_compression_refuses_bad_input COMMAND uniaxial_compression diameter=0.05)
  set_tests_properties(example_uniaxial_compression_refuses_bad_input PROPERTIES WILL_FAIL TRUE)
endif()

# Cone parameter study (issue 4, item 6): ice thicknesses x drift speeds against ISO 19906 and Ralston.
icedem_add_example(cone_parameter_study cone_parameter_study/main.cpp)
if(ICEDEM_BUILD_TESTS)
  # Smoke run of CI size (about 17 s on one core): 3 thicknesses x 3 speeds on a tiny sheet; every
  # run must break bonds and load the cone (exit code 0).
  add_test(NAME example_cone_parameter_study_smoke
           COMMAND cone_parameter_study thicknesses=0.1,0.12,0.15 speeds=0.5,1,1.5 layers=3 travel=0.15
                   cone.sheet_length=0.5 cone.sheet_width=0.4 cone.diameter=0.2 cone.neck_diameter=0.1 cone.ramp_time=0.1
                   output_dir=${CMAKE_CURRENT_BINARY_DIR}/smoke_cone_study)
  set_tests_properties(example_cone_parameter_study_smoke PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
  add_test(NAME example_cone_parameter_study_refuses_bad_input COMMAND cone_parameter_study thicknesses=0.1,-0.2)
  set_tests_properties(example_cone_parameter_study_refuses_bad_input PROPERTIES WILL_FAIL TRUE)
endif()
if(ICEDEM_HAVE_CUDA)
  add_executable(cone_parameter_study_cuda cone_parameter_study/main_cuda.cu)
  target_link_libraries(cone_parameter_study_cuda PRIVATE icedem::cuda)
endif()

# Broken ice on a cone (issue "Broken ice as dilated polyhedra"): Voronoi floes in a current.
icedem_add_example(broken_ice_cone broken_ice_cone/main.cpp)
if(ICEDEM_BUILD_TESTS)
  # Smoke run of CI size: 6 floes meet a small cone within 1 s; exit code 0 needs a positive mean Fx.
  add_test(NAME example_broken_ice_cone_smoke
           COMMAND broken_ice_cone field_length=0.5 field_width=0.3 floe_size=0.15 diameter=0.2 neck_diameter=0.1
                   gap=0.01 t_end=1 output_dir=${CMAKE_CURRENT_BINARY_DIR}/smoke_broken_ice)
  set_tests_properties(example_broken_ice_cone_smoke PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
  add_test(NAME example_broken_ice_cone_refuses_bad_input COMMAND broken_ice_cone concentration=1.5)
  set_tests_properties(example_broken_ice_cone_refuses_bad_input PROPERTIES WILL_FAIL TRUE)
endif()

# Ship in broken ice (issue 13): the floes of broken_ice_cone at rest, the hull of ship_level_ice.
icedem_add_example(ship_broken_ice ship_broken_ice/main.cpp)
if(ICEDEM_BUILD_TESTS)
  # Smoke run of CI size: a 1 m hull through 5 floes of 0.2 m; exit code 0 needs a load and a
  # positive mean resistance over the steady window; 3 VTK frames (floes as polygons, the hull).
  add_test(NAME example_ship_broken_ice_smoke
           COMMAND ship_broken_ice field_length=0.5 field_width=0.4 hull.length=1 hull.beam=0.2 hull.draft=0.1
                   hull.depth=0.2 hull.bow_length=0.2 hull.parallel_length=0.5 hull.bow_segments=6 gap=0.02
                   ramp_time=0.05 frame_every=0.5 output_dir=${CMAKE_CURRENT_BINARY_DIR}/smoke_ship_broken)
  set_tests_properties(example_ship_broken_ice_smoke PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
  # Refused before any work, naming the key: the 0.45 m beam of the default hull does not fit.
  add_test(NAME example_ship_broken_ice_refuses_bad_input COMMAND ship_broken_ice field_width=0.3)
  set_tests_properties(example_ship_broken_ice_refuses_bad_input PROPERTIES PASS_REGULAR_EXPRESSION
                       "error: field_width = 0.3 m")
endif()
if(ICEDEM_HAVE_CUDA)
  add_executable(ship_broken_ice_cuda ship_broken_ice/main_cuda.cu)
  target_link_libraries(ship_broken_ice_cuda PRIVATE icedem::cuda)
endif()
icedem_add_example(ship_broken_ice_study ship_broken_ice_study/main.cpp)
if(ICEDEM_BUILD_TESTS)
  # Smoke run of CI size: the smoke case above at 2 speeds x 2 floe fields (realizations), each
  # ended at its steady window's end; every run must meet a positive mean resistance (exit code
  # 0) and the fits are printed.
  add_test(NAME example_ship_broken_ice_study_smoke
           COMMAND ship_broken_ice_study speeds=0.5,0.7 ship.field_length=0.5 ship.field_width=0.4 ship.hull.length=1
                   ship.hull.beam=0.2 ship.hull.draft=0.1 ship.hull.depth=0.2 ship.hull.bow_length=0.2
                   ship.hull.parallel_length=0.5 ship.hull.bow_segments=6 ship.gap=0.02 ship.ramp_time=0.05
                   output_dir=${CMAKE_CURRENT_BINARY_DIR}/smoke_ship_broken_study)
  set_tests_properties(example_ship_broken_ice_study_smoke PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive"
                       PASS_REGULAR_EXPRESSION "mean resistance = .* v\\^")
  add_test(NAME example_ship_broken_ice_study_refuses_bad_input COMMAND ship_broken_ice_study speeds=0.3,-0.2)
  set_tests_properties(example_ship_broken_ice_study_refuses_bad_input PROPERTIES PASS_REGULAR_EXPRESSION
                       "error: parameter speeds = ")
endif()
