# Benchmarks: built with WHAM_BUILD_BENCH, never run as timed tests. Each
# prints its figures beside the anchors named in the issues.
add_executable(bench_sim bench_sim.c)
target_link_libraries(bench_sim PRIVATE wham)
target_compile_definitions(bench_sim PRIVATE WHAM_SCENES="${PROJECT_SOURCE_DIR}/scenes")
