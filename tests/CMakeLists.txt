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

if(WHAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

wham_add_suite(messages test_messages.c LIBS wham_lcmtypes PkgConfig::LCM)
find_program(LCM_LOGPLAYER lcm-logplayer HINTS /usr/bin REQUIRED)
wham_add_suite(logger test_logger.c LIBS wham_node)
target_compile_definitions(test_logger PRIVATE WHAM_LOGGER_BIN="$<TARGET_FILE:wham-logger>"
                           LCM_LOGPLAYER_BIN="${LCM_LOGPLAYER}")
add_dependencies(test_logger wham-logger)
# The lcm package from PyPI decodes what the C encoder wrote (skipped without it).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME python_decode COMMAND ${Python3_EXECUTABLE}
           ${PROJECT_SOURCE_DIR}/lcmtypes/test_python_decode.py $<TARGET_FILE:test_messages>
           ${WHAM_LCMTYPES_PYTHON_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python_decode.lcmlog)
  set_tests_properties(python_decode PROPERTIES SKIP_RETURN_CODE 77)
endif()
# The jar for lcm-spy holds every type.
if(TARGET wham_lcmtypes_java)
  add_test(NAME java_types_jar COMMAND ${CMAKE_COMMAND} -DJAR_EXE=${Java_JAR_EXECUTABLE}
           -DJAR=${CMAKE_BINARY_DIR}/lcmtypes/wham_types.jar "-DTYPES=${WHAM_LCM_TYPES}"
           -P ${PROJECT_SOURCE_DIR}/lcmtypes/check_jar.cmake)
endif()
