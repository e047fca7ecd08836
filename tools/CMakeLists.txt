# One executable per tool or process; main() parses, creates, runs, destroys.

# wham_add_tool(NAME SOURCES... [LIBS ...])
function(wham_add_tool name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE wham ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
endfunction()

add_subdirectory(node)
wham_add_tool(wham-logger wham-logger/main.c LIBS wham_node)
