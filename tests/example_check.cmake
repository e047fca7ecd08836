# Run examples/plan_and_simulate on a scene and check what it prints:
# exit 0, a path, a trajectory, a plant run as long as the trajectory plus
# 0.5 s, a finite final pose near the scene's goal region, an error that is
# the difference of the printed poses, and a goal verdict that agrees with
# the error and the tolerance. -DEXE, -DSCENE.
execute_process(COMMAND ${EXE} ${SCENE} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plan_and_simulate exited ${rc}:\n${err}")
endif()
set(num "(-?[0-9]+\\.[0-9]+)")
if(NOT out MATCHES "plan: found after [0-9]+ iterations, ([0-9]+) subgoals, path of ([0-9]+) subgoals")
  message(FATAL_ERROR "no plan line")
endif()
if(CMAKE_MATCH_2 LESS 2 OR CMAKE_MATCH_2 GREATER CMAKE_MATCH_1)
  message(FATAL_ERROR "a path of ${CMAKE_MATCH_2} subgoals out of ${CMAKE_MATCH_1}")
endif()
if(NOT out MATCHES "trajectory: [a-z_]+, ([0-9]+) samples, ${num} s")
  message(FATAL_ERROR "no trajectory line")
endif()
set(duration ${CMAKE_MATCH_2})
if(CMAKE_MATCH_1 LESS 100 OR duration LESS_EQUAL 0)
  message(FATAL_ERROR "a trajectory of ${CMAKE_MATCH_1} samples, ${duration} s")
endif()
if(NOT out MATCHES "quasi-static +0\\.000 - ")
  message(FATAL_ERROR "the mode timeline does not start quasi-static at 0")
endif()
if(NOT out MATCHES "plant: ([0-9]+) steps, ${num} s simulated")
  message(FATAL_ERROR "no plant line")
endif()
set(simulated ${CMAKE_MATCH_2})
# the run lasts the trajectory plus 0.5 s, to a step
execute_process(COMMAND awk "BEGIN{d=(${duration})+0.5-(${simulated}); if (d < 0) d = -d; exit !(d <= 0.0015)}"
                RESULT_VARIABLE bad)
if(bad)
  message(FATAL_ERROR "simulated ${simulated} s for a ${duration} s trajectory")
endif()
if(NOT out MATCHES "final pose: x ${num} m, y ${num} m, phi ${num} rad")
  message(FATAL_ERROR "no final pose")
endif()
set(fx ${CMAKE_MATCH_1})
set(fy ${CMAKE_MATCH_2})
set(fp ${CMAKE_MATCH_3})
if(NOT out MATCHES "goal pose: +x ${num} m, y ${num} m, phi ${num} rad")
  message(FATAL_ERROR "no goal pose")
endif()
set(gx ${CMAKE_MATCH_1})
set(gy ${CMAKE_MATCH_2})
set(gp ${CMAKE_MATCH_3})
if(NOT out MATCHES "error: ${num} m, ${num} m, ${num} rad \\(tolerance ${num} m, ${num} m, ${num} rad\\)")
  message(FATAL_ERROR "no error line")
endif()
set(ex ${CMAKE_MATCH_1})
set(ey ${CMAKE_MATCH_2})
set(ep ${CMAKE_MATCH_3})
set(tx ${CMAKE_MATCH_4})
set(ty ${CMAKE_MATCH_5})
set(tp ${CMAKE_MATCH_6})
if(NOT out MATCHES "goal: (reached|NOT reached)")
  message(FATAL_ERROR "no verdict")
endif()
set(verdict "${CMAKE_MATCH_1}")
# the printed error is the difference of the printed poses (to the printed
# digits); the object stayed in the hand (within 5 cm of the goal; whether it
# turned is the verdict's business: on the paper scene it does not, README
# "What does not work yet"); the verdict follows from the error and the tolerance
execute_process(COMMAND awk "function a(v){return v<0?-v:v}
  BEGIN{ if (a(a((${fx})-(${gx}))-(${ex})) > 1e-4 || a(a((${fy})-(${gy}))-(${ey})) > 1e-4 || a(a((${fp})-(${gp}))-(${ep})) > 1e-4) exit 11;
         if (${ex} > 0.05 || ${ey} > 0.05) exit 12;
         r = (${ex} <= ${tx} && ${ey} <= ${ty} && ${ep} <= ${tp});
         if (r != (\"${verdict}\" == \"reached\")) exit 13; exit 0 }"
                RESULT_VARIABLE bad)
if(bad EQUAL 11)
  message(FATAL_ERROR "the error is not the difference of the final and the goal pose")
elseif(bad EQUAL 12)
  message(FATAL_ERROR "the object left the hand: error ${ex} m, ${ey} m from the goal")
elseif(bad EQUAL 13)
  message(FATAL_ERROR "the verdict '${verdict}' does not follow from the error and the tolerance")
elseif(bad)
  message(FATAL_ERROR "awk failed: ${bad}")
endif()
