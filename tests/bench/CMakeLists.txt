# Benchmarks: built with WHAM_BUILD_BENCH, never run as timed tests. Each
# prints its figures beside the anchors named in the issues.

add_executable(bench_scene bench_scene.c)
target_link_libraries(bench_scene PRIVATE wham)
target_compile_definitions(bench_scene PRIVATE WHAM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_executable(bench_statics bench_statics.c)
target_link_libraries(bench_statics PRIVATE wham)

add_executable(bench_plan bench_plan.c)
target_link_libraries(bench_plan PRIVATE wham)
target_compile_definitions(bench_plan PRIVATE WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")
add_executable(bench_sim bench_sim.c)
target_link_libraries(bench_sim PRIVATE wham)
target_compile_definitions(bench_sim PRIVATE WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")
add_executable(bench_logger bench_logger.c)
target_link_libraries(bench_logger PRIVATE wham_node)
target_compile_definitions(bench_logger PRIVATE WHAM_LOGGER_BIN="$<TARGET_FILE:wham-logger>")
add_dependencies(bench_logger wham-logger)
add_executable(bench_traj bench_traj.c)
target_link_libraries(bench_traj PRIVATE wham)
target_compile_definitions(bench_traj PRIVATE WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")
# The pictures of a run: how long wham-run's last step takes.
add_executable(bench_draw bench_draw.c)
target_link_libraries(bench_draw PRIVATE wham_draw)
target_include_directories(bench_draw PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_draw PRIVATE WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")


# bench_lcp: wham's LCP solver beside Siconos numerics' lexicographic Lemke
# (Debian libsiconos-numerics-dev), linked only here and only when found.
add_executable(bench_lcp bench_lcp.c ../lcp_gen.c)
target_link_libraries(bench_lcp PRIVATE wham)
target_include_directories(bench_lcp PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_lcp PRIVATE WHAM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
                           WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")
find_path(SICONOS_INCLUDE_DIR siconos/numerics/LCP_Solvers.h)
find_library(SICONOS_NUMERICS_LIBRARY siconos_numerics)
if(SICONOS_INCLUDE_DIR AND SICONOS_NUMERICS_LIBRARY)
  target_include_directories(bench_lcp PRIVATE ${SICONOS_INCLUDE_DIR} ${SICONOS_INCLUDE_DIR}/siconos ${SICONOS_INCLUDE_DIR}/siconos/numerics)
  target_link_libraries(bench_lcp PRIVATE ${SICONOS_NUMERICS_LIBRARY})
  target_compile_definitions(bench_lcp PRIVATE WHAM_HAVE_SICONOS=1)
else()
  message(STATUS "Siconos numerics not found: bench_lcp runs wham alone")
endif()
# A paper-scene run written as a log, and wham-replay's steps on it.
add_executable(bench_replay bench_replay.c ../run_log.c)
target_link_libraries(bench_replay PRIVATE wham_replay wham_node)
target_include_directories(bench_replay PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_replay PRIVATE WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")
# The whole run through the processes (wall time of wham-run).
add_executable(bench_run bench_run.c)
target_compile_definitions(bench_run PRIVATE WHAM_RUN_BIN="$<TARGET_FILE:wham-run>"
                           WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")
add_dependencies(bench_run wham-run)
