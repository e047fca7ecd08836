# wham-run leaves the log, the pictures and summary.json in its out
# directory (it calls wham-replay at the end), and wham-replay --verify
# re-simulates that log exactly, friction included (read from the plant's
# status). -DRUN=... -DREPLAY=... -DSCENE=... -DOUT=...
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${RUN} ${SCENE} --mu random --seed 5 --out ${OUT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
# 0 goal reached, 1 goal missed: both are finished runs; 2 or a crash is not
if(NOT (rc EQUAL 0 OR rc EQUAL 1))
  message(FATAL_ERROR "wham-run exited ${rc}\n${out}\n${err}")
endif()
foreach(f run.lcmlog summary.json scene.png subgoals.png network.svg torque.png angle.png motion.png frames/frame_000.png)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "wham-run left no ${f} in ${OUT}\n${out}\n${err}")
  endif()
endforeach()
execute_process(COMMAND ${REPLAY} ${OUT}/run.lcmlog --verify --no-pictures --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "wham-replay --verify exited ${rc}\n${out}\n${err}")
endif()
string(JSON outcome GET "${out}" verify outcome)
string(JSON dev GET "${out}" verify max_deviation)
string(JSON from GET "${out}" verify mu_from)
if(NOT outcome STREQUAL "match" OR NOT dev EQUAL 0 OR NOT from STREQUAL "log")
  message(FATAL_ERROR "verify: ${outcome}, deviation ${dev}, friction from ${from}")
endif()
