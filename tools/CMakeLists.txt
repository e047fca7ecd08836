# One executable per tool or process; main() parses, creates, runs, destroys.

# wham_add_tool(NAME SOURCES... [LIBS ...])
function(wham_add_tool name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE wham ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
endfunction()

wham_add_tool(wham-lcp wham-lcp/main.c common/json.c)
