# One executable per tool or process; main() parses, creates, runs, destroys.

# wham_add_tool(NAME SOURCES... [LIBS ...])
function(wham_add_tool name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE wham ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
endfunction()

# Code shared by the tools (command lines, JSON output).
add_library(wham_cli STATIC common/cli.c common/json.c)
target_include_directories(wham_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(wham_cli PUBLIC wham)

wham_add_tool(wham-inspect wham-inspect/main.c wham-inspect/inspect.c LIBS wham_cli)
wham_add_tool(wham-sim wham-sim/main.c wham-sim/simtool.c LIBS wham_cli)
wham_add_tool(wham-trajectory wham-trajectory/main.c wham-trajectory/traj_tool.c LIBS wham_cli)

add_subdirectory(node)
wham_add_tool(wham-logger wham-logger/main.c LIBS wham_node)
# The pictures of a run (scene, subgoals, network, torque, angle, motion),
# drawn with cairo from plain structs; wham-replay calls it.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(wham_draw STATIC replay/draw.c replay/draw_bodies.c replay/draw_plot.c
            replay/draw_network.c)
target_include_directories(wham_draw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/replay)
target_link_libraries(wham_draw PUBLIC wham PkgConfig::CAIRO)
wham_add_tool(wham-planner wham-planner/main.c wham-planner/planner_tool.c LIBS wham_cli)
wham_add_tool(wham-lcp wham-lcp/main.c LIBS wham_cli)
# wham-replay: a run's log to its summary, check and pictures.
add_library(wham_replay STATIC replay/replay.c replay/replay_summary.c replay/replay_verify.c
            replay/replay_draw.c replay/replay_run.c)
target_include_directories(wham_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/replay)
target_link_libraries(wham_replay PUBLIC wham_draw wham_node wham_cli)
wham_add_tool(wham-replay wham-replay/main.c LIBS wham_replay)

wham_add_tool(wham-plant wham-plant/main.c wham-plant/plant_node.c LIBS wham_node wham_cli)
# Process mode of wham-trajectory and wham-planner (--lcm-url): publishing and the controller.
target_sources(wham-trajectory PRIVATE wham-trajectory/traj_node.c)
target_link_libraries(wham-trajectory PRIVATE wham_node)
target_sources(wham-planner PRIVATE wham-planner/planner_node.c)
target_link_libraries(wham-planner PRIVATE wham_node)
wham_add_tool(wham-run wham-run/main.c wham-run/run.c LIBS wham_node wham_cli)
add_dependencies(wham-run wham-logger wham-plant wham-trajectory wham-planner wham-replay)

install(TARGETS wham-inspect wham-lcp wham-sim wham-planner wham-trajectory wham-plant wham-run
                wham-logger wham-replay
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
