# Benchmarks: built with WHAM_BUILD_BENCH, never run as timed tests. Each
# prints its figures beside the anchors named in the issues.

# The pictures of a run: how long wham-run's last step takes.
add_executable(bench_draw bench_draw.c)
target_link_libraries(bench_draw PRIVATE wham_draw)
target_include_directories(bench_draw PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_draw PRIVATE WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")
