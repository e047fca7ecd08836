# Check suites, one per module, registered with ctest. Test data lives in
# tests/data (the suites find it through WHAM_TEST_DATA) and the shipped
# scenes through WHAM_SCENES.

# wham_add_suite(NAME SOURCES... [LIBS ...]) builds test_NAME and registers it.
function(wham_add_suite name)
  cmake_parse_arguments(S "" "" "LIBS" ${ARGN})
  add_executable(test_${name} ${S_UNPARSED_ARGUMENTS})
  target_link_libraries(test_${name} PRIVATE wham PkgConfig::CHECK ${S_LIBS})
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                             ${PROJECT_SOURCE_DIR}/lib/src)
  target_compile_definitions(test_${name} PRIVATE
    WHAM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")
  add_test(NAME ${name} COMMAND test_${name})
endfunction()

wham_add_suite(geom test_geom.c)
wham_add_suite(contact test_contact.c)
wham_add_suite(dynamics test_dynamics.c)
wham_add_suite(sim test_sim.c ${PROJECT_SOURCE_DIR}/tools/wham-sim/simtool.c LIBS wham_cli)
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/tools)
wham_add_suite(lcp test_lcp.c lcp_gen.c)
# Allocation failure walked over every create/load path (KLU's allocations
# included, through SuiteSparse_config).
wham_add_suite(alloc_fail test_alloc_fail.c lcp_gen.c LIBS ${SUITESPARSE_LIBRARIES})
target_include_directories(test_alloc_fail PRIVATE ${SUITESPARSE_INCLUDE_DIR})
wham_add_suite(scene test_scene.c)
wham_add_suite(statics test_statics.c)
wham_add_suite(statics_scenes test_statics_scenes.c)
wham_add_suite(draw test_draw.c LIBS wham_draw)
wham_add_suite(plan test_plan.c)
# its two long cases run as tests of their own, so that ctest -j spreads them
set_tests_properties(plan PROPERTIES ENVIRONMENT "CK_EXCLUDE_TAGS=generated sweeps")
add_test(NAME plan_generated COMMAND test_plan)
set_tests_properties(plan_generated PROPERTIES ENVIRONMENT "CK_INCLUDE_TAGS=generated")
add_test(NAME plan_sweeps COMMAND test_plan)
set_tests_properties(plan_sweeps PROPERTIES ENVIRONMENT "CK_INCLUDE_TAGS=sweeps")

add_subdirectory(fuzz)
# wham-replay: logs written by the suite, the tool run as a process and
# lcm-logplayer replaying into --live; fontconfig's own allocations are
# suppressed for the tool under LeakSanitizer.
wham_add_suite(replay test_replay.c LIBS wham_replay)
target_compile_definitions(test_replay PRIVATE WHAM_REPLAY_BIN="$<TARGET_FILE:wham-replay>")
add_dependencies(test_replay wham-replay)
set_tests_properties(replay PROPERTIES ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/data/replay/lsan.supp")

if(WHAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Command-line refusal of bad scenes: every tests/data/scenes/bad_*.yaml whose
# first line reads "# expect: LINE: TEXT" must make wham-inspect exit 2 with
# FILE:LINE: and TEXT on stderr, and print nothing on stdout.
file(GLOB _bad_scenes ${CMAKE_CURRENT_SOURCE_DIR}/data/scenes/bad_*.yaml)
foreach(_f ${_bad_scenes})
  file(STRINGS ${_f} _first LIMIT_COUNT 1)
  if(_first MATCHES "^# expect: ([0-9]+): (.*)$")
    get_filename_component(_name ${_f} NAME_WE)
    string(REPLACE "\\;" "@SEMI@" _text "${CMAKE_MATCH_2}")
    string(REPLACE ";" "@SEMI@" _text "${_text}")
    set(_line ${CMAKE_MATCH_1})
    add_test(NAME cli_${_name}
             COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-inspect> -DINPUT=${_f}
                     -DEXPECT_LINE=${_line} "-DEXPECT_TEXT=${_text}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
  endif()
endforeach()
# Inputs that cannot carry an expectation line of their own.
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${_gen})
file(WRITE ${_gen}/empty.yaml "")
string(ASCII 1 2 3 200 255 7 127 27 _garbage)
file(WRITE ${_gen}/garbage.yaml "${_garbage}\n\t: - [ ] } {")
foreach(_case empty garbage)
  add_test(NAME cli_scene_${_case}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-inspect> -DINPUT=${_gen}/${_case}.yaml
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
endforeach()
add_test(NAME cli_scene_missing_file
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-inspect>
                 -DINPUT=${CMAKE_CURRENT_BINARY_DIR}/no-such-scene.yaml "-DEXPECT_TEXT=No such file"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
add_test(NAME cli_inspect_bad_config
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-inspect>
                 -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml "-DARGS=--config 1,2,nan,4,5"
                 "-DEXPECT_TEXT=--config" -DNO_NAME=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
# The main job's first tool runs on every shipped scene.
foreach(_s paper_hexagon regular_hexagon pentagon)
  add_test(NAME cli_inspect_${_s} COMMAND wham-inspect ${PROJECT_SOURCE_DIR}/scenes/${_s}.yaml --json)
endforeach()

# The install rules cannot rot: outside programs (the library, the message
# types, the installed example) build and run against an installed copy,
# through find_package(wham) and through pkg-config; Python reads a message
# with the installed module.
add_test(NAME install_outside_program
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/outside
                 -DSCENE=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml -DWORK=${CMAKE_CURRENT_BINARY_DIR}/outside
                 -DSANITIZE=${WHAM_SANITIZE} -DEXPECT_JAR=$<TARGET_EXISTS:wham_lcmtypes_java>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/outside/run.cmake)

# The example runs and prints a consistent account of a run (on the paper
# scene the goal is currently missed by 1.33 cm; the example says so and
# exits 0).
add_test(NAME example_plan_and_simulate
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:plan_and_simulate>
                 -DSCENE=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/example_check.cmake)

# wham-inspect's JSON keys are a contract.
add_test(NAME cli_inspect_json_keys
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-inspect>
                 "-DARGS=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml --json --vel-finger left --joint-speed -0.5"
                 "-DKEYS=contacts.0.body;contacts.0.kind;contacts.0.object_feature;contacts.0.body_feature;contacts.0.point;contacts.0.normal;contacts.0.gap;Gn;Gt;Jn;Jt;fk.object_velocity;fk.torque_finger_velocity;fk.sliding_velocity;torque_range.mu_min;torque_range.mu_max;torque_range.intersection;torque_range.robust;status"
                 "-DEQUALS=contacts.0.body=palm;contacts.2.body=left;contacts.3.body=right;contacts.0.kind=object_vertex;status=ok"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_json.cmake)
add_test(NAME cli_inspect_bad_vel_finger
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-inspect>
                 -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml "-DARGS=--vel-finger middle"
                 "-DEXPECT_TEXT=--vel-finger" -DNO_NAME=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
# wham-planner: a path on the paper's scene (exit 0, the JSON keys of the
# issue), an unreachable goal (exit 1 with the reason), bad input (exit 2).
set(_pe ${CMAKE_CURRENT_SOURCE_DIR}/data/plan/expect_exit.cmake)
add_test(NAME cli_planner_paper_json
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-planner> -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 "-DARGS=--seed 3 --json" -DEXPECT_RC=0
                 "-DEXPECT_OUT_REGEX=^[{]\"found\":true,\"iterations\":[0-9]+,\"subgoals\":[0-9]+,\"path_length\":[0-9]+,\"path\":[[]0(,[0-9]+)+[]],\"ms\":[0-9.e+-]+,\"closest\":[{]\"distance\":[0-9.e+-]+,\"pose\":[[][^]]*[]],\"event\":\"goal\",\"from\":[0-9]+[}][}]\n$"
                 -P ${_pe})
add_test(NAME cli_planner_unreachable
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-planner> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/plan/unreachable.yaml
                 "-DARGS=--json" -DEXPECT_RC=1 "-DEXPECT_ERR=no path to the goal"
                 "-DEXPECT_OUT_REGEX=^[{]\"found\":false," -P ${_pe})
# the regular hexagon's first design has no path: exit 1, and the closest
# approach is named with what stopped it (README, "Scenes")
add_test(NAME cli_planner_regular_hexagon_level_palm
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-planner> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/plan/regular_hexagon_level_palm.yaml
                 -DEXPECT_RC=1 "-DEXPECT_ERR=phi 0.423390 rad (goal x -0.040000, y 0.043301, phi 1.047195; 12.48 tolerances away), where the right finger turning ccw from subgoal 7 stopped: no compressive equilibrium at mu* within the torque limit, and no caging"
                 -P ${_pe})
# with the velocity finger's own torque limit the paper scene's tipping
# edges are infeasible and no path is left (README, "What does not work yet")
add_test(NAME cli_planner_velocity_finger_limited
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-planner> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/traj/hexagon_far_slide.yaml
                 "-DARGS=--v-torque-share 0.8" -DEXPECT_RC=1 "-DEXPECT_ERR=no path to the goal" -P ${_pe})
add_test(NAME cli_planner_velocity_finger_limited_paper
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-planner> -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 "-DARGS=--v-torque-share 0.8" -DEXPECT_RC=0 -P ${_pe})
add_test(NAME cli_planner_bad_goal_share
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-planner> -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 "-DARGS=--goal-share 1.5" -DEXPECT_RC=2 "-DEXPECT_ERR=--goal-share" -P ${_pe})
# the whole tolerance instead of the scene's half: a path still, ending further from the goal
add_test(NAME cli_planner_goal_share
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-planner> -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 "-DARGS=--goal-share 1" -DEXPECT_RC=0 -P ${_pe})
add_test(NAME cli_planner_bad_v_torque_share
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-planner> -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 "-DARGS=--v-torque-share -1" -DEXPECT_RC=2 "-DEXPECT_ERR=--v-torque-share" -P ${_pe})
add_test(NAME cli_planner_bad_seed
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-planner> -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 "-DARGS=--seed -3" -DEXPECT_RC=2 "-DEXPECT_ERR=--seed" -P ${_pe})
add_test(NAME cli_planner_missing_scene
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-planner>
                 -DINPUT=${CMAKE_CURRENT_BINARY_DIR}/no-such-scene.yaml "-DEXPECT_TEXT=No such file"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)

# Phase 2. traj_execute is the decisive test: the plant executes the paper
# scene's trajectory for 5 friction values and 20 per-contact draws, and
# every run must reach the goal.
wham_add_suite(traj test_traj.c)
add_test(NAME traj_execute COMMAND test_traj)
set_tests_properties(traj_execute PROPERTIES ENVIRONMENT "WHAM_TRAJ_EXECUTE=1;CK_RUN_CASE=execution")
# wham-trajectory: bad input exits 2 with one message; no path exits 1 with
# the reason; the paper scene prints its timeline beside the paper's and
# exits 0, and with --execute every run reaches the goal; the first design of
# the paper scene exits 1 naming the dynamic interval no torque verifies;
# JSON keys.
add_test(NAME cli_trajectory_bad_scene
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-trajectory> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/scenes/bad_negative_mass.yaml
                 -DEXPECT_LINE=15 "-DEXPECT_TEXT=object.mass" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
add_test(NAME cli_trajectory_bad_seed
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-trajectory> -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 "-DARGS=--seed -3" "-DEXPECT_TEXT=--seed" -DNO_NAME=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
add_test(NAME cli_trajectory_bad_time
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-trajectory> -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 "-DARGS=--segment-time 0" "-DEXPECT_TEXT=--segment-time" -DNO_NAME=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
add_test(NAME cli_trajectory_unreachable
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-trajectory> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/plan/unreachable.yaml
                 -DEXPECT_RC=1 "-DEXPECT_ERR=no path to the goal" -P ${CMAKE_CURRENT_SOURCE_DIR}/data/plan/expect_exit.cmake)
add_test(NAME cli_trajectory_paper
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-trajectory> -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 -DEXPECT_RC=0 "-DARGS=--execute"
                 "-DEXPECT_OUT_REGEX=trajectory ok.*mode timeline:.*quasi-static.*dynamic.*caging.*goal at [0-9.]+ s.*paper [(]Fig. 7[)].*execution: 25 of 25 runs reached the goal"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/data/plan/expect_exit.cmake)
add_test(NAME cli_trajectory_far_slide
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-trajectory> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/traj/hexagon_far_slide.yaml
                 -DEXPECT_RC=1 "-DEXPECT_ERR=no trajectory for the plan"
                 "-DEXPECT_OUT_REGEX=mode timeline:.*quasi-static.*dynamic.*NOT verified.*caging"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/data/plan/expect_exit.cmake)
add_test(NAME cli_trajectory_json_keys
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-trajectory> -DEXPECT_RC=0
                 "-DARGS=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml --json --samples"
                 "-DKEYS=outcome;duration;samples;segments.0.vel_finger;intervals.0.mode;intervals.1.tau;trajectory.0.theta_v;trajectory.0.tau_t;trajectory.0.mu_min;trajectory.0.mu_max;trajectory.0.intersection"
                 "-DEQUALS=intervals.0.mode=quasi-static;intervals.1.mode=dynamic;intervals.2.mode=caging;outcome=ok"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_json.cmake)
add_test(NAME cli_trajectory_json_unverified
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-trajectory> -DEXPECT_RC=1
                 "-DARGS=${CMAKE_CURRENT_SOURCE_DIR}/data/traj/hexagon_far_slide.yaml --json"
                 "-DKEYS=outcome;intervals.1.tau"
                 "-DEQUALS=intervals.1.mode=dynamic;outcome=unverified"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_json.cmake)
wham_add_suite(messages test_messages.c LIBS wham_lcmtypes PkgConfig::LCM)
find_program(LCM_LOGPLAYER lcm-logplayer HINTS /usr/bin REQUIRED)
wham_add_suite(logger test_logger.c LIBS wham_node)
target_compile_definitions(test_logger PRIVATE WHAM_LOGGER_BIN="$<TARGET_FILE:wham-logger>"
                           LCM_LOGPLAYER_BIN="${LCM_LOGPLAYER}")
add_dependencies(test_logger wham-logger)
# The lcm package from PyPI decodes what the C encoder wrote (skipped without it).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME python_decode COMMAND ${Python3_EXECUTABLE}
           ${PROJECT_SOURCE_DIR}/lcmtypes/test_python_decode.py $<TARGET_FILE:test_messages>
           ${WHAM_LCMTYPES_PYTHON_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python_decode.lcmlog
           ${PROJECT_SOURCE_DIR}/lcmtypes)
  set_tests_properties(python_decode PROPERTIES SKIP_RETURN_CODE 77)
  # the shipped scenes are what tools/scene-design writes from their designs,
  # and the tool's evaluation of the paper scene sees what wham-trajectory does
  add_test(NAME scene_designs_match
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scene_design_check.py ${PROJECT_SOURCE_DIR})
  add_test(NAME scene_design_evaluate
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/scene-design/scene_design.py evaluate
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/traj/paper_design.json --trajectory $<TARGET_FILE:wham-trajectory>
                   --seeds 1 --draws 20)
  set_tests_properties(scene_design_evaluate PROPERTIES
                       PASS_REGULAR_EXPRESSION "seed 1: verified, modes caging,dynamic,quasi-static, 25 of 25 runs reached the goal")
endif()
# The jar for lcm-spy holds every type.
if(TARGET wham_lcmtypes_java)
  add_test(NAME java_types_jar COMMAND ${CMAKE_COMMAND} -DJAR_EXE=${Java_JAR_EXECUTABLE}
           -DJAR=${CMAKE_BINARY_DIR}/lcmtypes/wham_types.jar "-DTYPES=${WHAM_LCM_TYPES}"
           -P ${PROJECT_SOURCE_DIR}/lcmtypes/check_jar.cmake)
endif()
# wham-sim: bad input exits 2 with one clear message, the shipped scenes run,
# and a JSON sample carries the keys of its contract.
add_test(NAME cli_sim_bad_scene
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-sim> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/scenes/bad_negative_mass.yaml
                 -DEXPECT_LINE=15 "-DEXPECT_TEXT=object.mass" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
add_test(NAME cli_sim_missing_file
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-sim> -DINPUT=${CMAKE_CURRENT_BINARY_DIR}/no-such-scene.yaml
                 "-DEXPECT_TEXT=No such file" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
foreach(_case "mu=--mu -0.1" "torques=--torques 1,nan" "duration=--duration 0" "seed=--seed -3")
  string(REGEX MATCH "^([a-z]+)=(.*)$" _m "${_case}")
  add_test(NAME cli_sim_bad_${CMAKE_MATCH_1}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-sim> -DINPUT=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                   "-DARGS=${CMAKE_MATCH_2}" "-DEXPECT_TEXT=--${CMAKE_MATCH_1}" -DNO_NAME=ON
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
endforeach()
foreach(_s paper_hexagon regular_hexagon pentagon)
  add_test(NAME cli_sim_${_s} COMMAND wham-sim ${PROJECT_SOURCE_DIR}/scenes/${_s}.yaml --duration 0.5 --mu random)
endforeach()
add_test(NAME cli_sim_json_keys
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-sim>
                 "-DARGS=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml --json --duration 0.01 --sample 0.01"
                 "-DKEYS=t;object;object.2;joints;joints.1;contacts.0.body;contacts.0.point;contacts.0.normal;contacts.0.p_n;contacts.0.mode"
                 "-DEQUALS=contacts.0.body=palm;contacts.2.body=left;contacts.3.body=right;contacts.0.mode=rolling"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_json.cmake)
# wham-lcp exit codes: 0 all solved, 1 some not (a ray), 2 unreadable input;
# --json prints one object per problem with the documented keys.
set(_lcpd ${CMAKE_CURRENT_SOURCE_DIR}/data/lcp)
add_test(NAME lcp_tool_solved COMMAND sh -c "$<TARGET_FILE:wham-lcp> ${_lcpd}/lcp_deudeu.dat ${_lcpd}/text_sample.lcp --repeat 3")
add_test(NAME lcp_tool_ray COMMAND sh -c "$<TARGET_FILE:wham-lcp> ${_lcpd}/lcp_Pang_isolated_sol_perturbed.dat; test $? -eq 1")
add_test(NAME lcp_tool_bad_input COMMAND sh -c "$<TARGET_FILE:wham-lcp> ${_lcpd}/README.md; test $? -eq 2")
add_test(NAME lcp_tool_json COMMAND sh -c "$<TARGET_FILE:wham-lcp> --json ${_lcpd}/text_sample.lcp | grep -c '^{\"file\":.*\"index\":.*\"name\":.*\"n\":.*\"outcome\":\"solved\",\"pivots\":.*\"residual\":.*\"us_median\":.*\"z\":\\[' | grep -qx 3")
# Siconos MLCP files: the free rows reported (nfree), every problem solved;
# a rectangular one refused with its file and line, exit 2.
set(_mlcpd ${CMAKE_CURRENT_SOURCE_DIR}/data/mlcp)
add_test(NAME lcp_tool_mlcp COMMAND sh -c "$<TARGET_FILE:wham-lcp> --json ${_mlcpd}/diodeBridge_mlcp.dat ${_mlcpd}/m2n1_mlcp.dat > lcp_tool_mlcp.json && grep -c '\"n\":7,\"nfree\":3,\"outcome\":\"solved\"' lcp_tool_mlcp.json | grep -qx 1 && grep -c '\"n\":3,\"nfree\":1,\"outcome\":\"solved\"' lcp_tool_mlcp.json | grep -qx 1")
# hand-made MLCPs with an equality row that is the sum of two others: solved
# by both back ends with the row found redundant (exit 0); with the row's
# constant changed, the rows contradict each other: a ray, exit 1.
add_test(NAME lcp_tool_mlcp_redundant COMMAND sh -c "for b in dense sparse; do $<TARGET_FILE:wham-lcp> --json --backend $b ${_mlcpd}/handmade_redundant_row.dat || exit 1; done > lcp_tool_mlcp_redundant.json && grep -c '\"n\":4,\"nfree\":3,\"outcome\":\"solved\".*\"redundant_rows\":1,\"z\":\\[' lcp_tool_mlcp_redundant.json | grep -qx 2")
add_test(NAME lcp_tool_mlcp_contradicting COMMAND sh -c "$<TARGET_FILE:wham-lcp> ${_mlcpd}/handmade_contradicting_rows.dat > lcp_tool_mlcp_contra.txt; test $? -eq 1 && grep -q ' ray pivots=0 .* redundant_rows=1' lcp_tool_mlcp_contra.txt")
add_test(NAME lcp_tool_mlcp_rectangular COMMAND sh -c "$<TARGET_FILE:wham-lcp> ${_mlcpd}/Rectangular_mlcp.dat 2> lcp_tool_mlcp_err.txt; test $? -eq 2 && grep -q 'Rectangular_mlcp.dat:9: a rectangular MLCP (3 rows, 2 columns) is not supported' lcp_tool_mlcp_err.txt")

# The processes of a run, end to end (each case on its own private LCM URL).
find_program(LCM_LOGPLAYER lcm-logplayer PATHS /usr/bin NO_DEFAULT_PATH)
find_program(LCM_LOGPLAYER lcm-logplayer)
wham_add_suite(planner_node test_planner_node.c LIBS wham_node)
target_compile_definitions(test_planner_node PRIVATE WHAM_PLANNER_BIN="$<TARGET_FILE:wham-planner>")
add_dependencies(test_planner_node wham-planner)
wham_add_suite(system test_system.c LIBS wham_node)
target_compile_definitions(test_system PRIVATE WHAM_RUN_BIN="$<TARGET_FILE:wham-run>"
                           WHAM_PLANT_BIN="$<TARGET_FILE:wham-plant>"
                           WHAM_TRAJECTORY_BIN="$<TARGET_FILE:wham-trajectory>"
                           LCM_LOGPLAYER="${LCM_LOGPLAYER}")
add_dependencies(test_system wham-run)
# Bad input to the processes of a run: exit 2 with one message, nothing on stdout.
set(_bad ${CMAKE_CURRENT_SOURCE_DIR}/data/scenes/bad_negative_mass.yaml)
set(_ok ${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml)
foreach(_tool wham-run wham-plant)
  add_test(NAME cli_${_tool}_bad_scene
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:${_tool}> -DINPUT=${_bad} "-DEXPECT_TEXT=mass"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
  add_test(NAME cli_${_tool}_bad_mu
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:${_tool}> -DINPUT=${_ok} "-DARGS=--mu -1"
                   "-DEXPECT_TEXT=--mu" -DNO_NAME=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
endforeach()
add_test(NAME cli_wham-plant_bad_drop
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-plant> -DINPUT=${_ok} "-DARGS=--drop-commands 1.5"
                 "-DEXPECT_TEXT=--drop-commands" -DNO_NAME=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
foreach(_case "pace=--pace -1" "idle-timeout=--idle-timeout x")
  string(REGEX MATCH "^([a-z-]+)=(.*)$" _m "${_case}")
  add_test(NAME cli_wham-plant_bad_${CMAKE_MATCH_1}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-plant> -DINPUT=${_ok} "-DARGS=${CMAKE_MATCH_2}"
                   "-DEXPECT_TEXT=--${CMAKE_MATCH_1}" -DNO_NAME=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
endforeach()
add_test(NAME cli_wham-trajectory_node_bad_scene
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-trajectory> -DINPUT=${_bad} "-DARGS=--node"
                 "-DEXPECT_TEXT=mass" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
add_test(NAME cli_wham-trajectory_node_bad_plan_log
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wham-trajectory> -DINPUT=${_ok}
                 "-DARGS=--plan-log ${CMAKE_CURRENT_BINARY_DIR}/no-such.lcmlog --lcm-url memq://"
                 "-DEXPECT_TEXT=cannot open the log" -DNO_NAME=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.cmake)
if(WHAM_SANITIZE)
  target_compile_definitions(test_system PRIVATE WHAM_SANITIZED)
endif()

# The README's first command leaves the pictures in its out directory, and
# the log it writes re-simulates exactly.
add_test(NAME run_leaves_pictures_and_verifies
         COMMAND ${CMAKE_COMMAND} -DRUN=$<TARGET_FILE:wham-run> -DREPLAY=$<TARGET_FILE:wham-replay>
                 -DSCENE=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run_out
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_leaves_pictures.cmake)
set_tests_properties(run_leaves_pictures_and_verifies PROPERTIES TIMEOUT 600
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/data/replay/lsan.supp")

# Faults on the bus (test_faults.c): one ctest per case, each on its own
# private URLs; wham_fault_relay reorders and duplicates commands between the
# controller's URL and the plant's.
add_executable(wham_fault_relay fault_relay.c)
target_link_libraries(wham_fault_relay PRIVATE wham_node wham_cli)
add_executable(test_faults test_faults.c)
target_link_libraries(test_faults PRIVATE wham wham_node PkgConfig::CHECK)
target_compile_definitions(test_faults PRIVATE WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes"
                           WHAM_RUN_BIN="$<TARGET_FILE:wham-run>"
                           WHAM_PLANT_BIN="$<TARGET_FILE:wham-plant>"
                           WHAM_TRAJECTORY_BIN="$<TARGET_FILE:wham-trajectory>"
                           WHAM_PLANNER_BIN="$<TARGET_FILE:wham-planner>"
                           WHAM_LOGGER_BIN="$<TARGET_FILE:wham-logger>"
                           WHAM_REPLAY_BIN="$<TARGET_FILE:wham-replay>"
                           WHAM_FAULT_RELAY_BIN="$<TARGET_FILE:wham_fault_relay>")
if(WHAM_SANITIZE)
  target_compile_definitions(test_faults PRIVATE WHAM_SANITIZED)
endif()
add_dependencies(test_faults wham-run wham-plant wham-trajectory wham-planner wham-logger wham-replay wham_fault_relay)
foreach(_case reorder_duplicate plant_restart run_second_plant plan_twice_same plan_twice_different logger_late)
  add_test(NAME faults_${_case} COMMAND test_faults)
  set_tests_properties(faults_${_case} PROPERTIES ENVIRONMENT "CK_RUN_CASE=${_case}"
                       TIMEOUT $<IF:$<BOOL:${WHAM_SANITIZE}>,2400,300>)
endforeach()
