# cmake -DFILES="a;b;..." -P check_outputs.cmake: fail unless every file exists.
# lcm-gen 1.3.1 reports some errors only on stdout and still exits 0.
foreach(_f ${FILES})
  if(NOT EXISTS "${_f}")
    message(FATAL_ERROR "lcm-gen did not produce ${_f}")
  endif()
endforeach()
