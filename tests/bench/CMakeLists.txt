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
# The whole run through the processes (wall time of wham-run).
add_executable(bench_run bench_run.c)
target_compile_definitions(bench_run PRIVATE WHAM_RUN_BIN="$<TARGET_FILE:wham-run>"
                           WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")
add_dependencies(bench_run wham-run)
