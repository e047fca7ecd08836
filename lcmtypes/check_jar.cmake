# cmake -DJAR_EXE=jar -DJAR=wham_types.jar "-DTYPES=config;contact;..." -P check_jar.cmake:
# fail unless the jar holds wham/<type>_t.class for every type.
execute_process(COMMAND ${JAR_EXE} tf ${JAR} OUTPUT_VARIABLE _list RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "cannot list ${JAR}")
endif()
foreach(_t ${TYPES})
  string(FIND "${_list}" "wham/${_t}_t.class" _at)
  if(_at EQUAL -1)
    message(FATAL_ERROR "${JAR} lacks wham/${_t}_t.class")
  endif()
endforeach()
message(STATUS "${JAR} holds every wham type")
