# Benchmarks: built with WHAM_BUILD_BENCH, never run as timed tests. Each
# prints its figures beside the anchors named in the issues.

# bench_lcp: wham's LCP solver beside Siconos numerics' lexicographic Lemke
# (Debian libsiconos-numerics-dev), linked only here and only when found.
add_executable(bench_lcp bench_lcp.c ../lcp_gen.c)
target_link_libraries(bench_lcp PRIVATE wham)
target_include_directories(bench_lcp PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_lcp PRIVATE WHAM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
find_path(SICONOS_INCLUDE_DIR siconos/numerics/LCP_Solvers.h)
find_library(SICONOS_NUMERICS_LIBRARY siconos_numerics)
if(SICONOS_INCLUDE_DIR AND SICONOS_NUMERICS_LIBRARY)
  target_include_directories(bench_lcp PRIVATE ${SICONOS_INCLUDE_DIR} ${SICONOS_INCLUDE_DIR}/siconos ${SICONOS_INCLUDE_DIR}/siconos/numerics)
  target_link_libraries(bench_lcp PRIVATE ${SICONOS_NUMERICS_LIBRARY})
  target_compile_definitions(bench_lcp PRIVATE WHAM_HAVE_SICONOS=1)
else()
  message(STATUS "Siconos numerics not found: bench_lcp runs wham alone")
endif()
