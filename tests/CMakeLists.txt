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
wham_add_suite(lcp test_lcp.c lcp_gen.c)

if(WHAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# wham-lcp exit codes: 0 all solved, 1 some not (a ray), 2 unreadable input;
# --json prints one object per problem with the documented keys.
set(_lcpd ${CMAKE_CURRENT_SOURCE_DIR}/data/lcp)
add_test(NAME lcp_tool_solved COMMAND sh -c "$<TARGET_FILE:wham-lcp> ${_lcpd}/lcp_deudeu.dat ${_lcpd}/text_sample.lcp --repeat 3")
add_test(NAME lcp_tool_ray COMMAND sh -c "$<TARGET_FILE:wham-lcp> ${_lcpd}/lcp_Pang_isolated_sol_perturbed.dat; test $? -eq 1")
add_test(NAME lcp_tool_bad_input COMMAND sh -c "$<TARGET_FILE:wham-lcp> ${_lcpd}/README.md; test $? -eq 2")
add_test(NAME lcp_tool_json COMMAND sh -c "$<TARGET_FILE:wham-lcp> --json ${_lcpd}/text_sample.lcp | grep -c '^{\"file\":.*\"index\":.*\"name\":.*\"n\":.*\"outcome\":\"solved\",\"pivots\":.*\"residual\":.*\"us_median\":.*\"z\":\\[' | grep -qx 3")
