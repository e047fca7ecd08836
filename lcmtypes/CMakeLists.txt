# LCM message types of package wham; lcm-gen runs at build time.
#
# C:      build/lcmtypes/c/wham_*.{c,h} in the library wham_lcmtypes
#         (libwham_lcmtypes), together with wham_msg.c (decoding that
#         validates lengths first).
# Python: build/lcmtypes/python/wham/ (for the `lcm` package from PyPI).
# Java:   build/lcmtypes/wham_types.jar (for lcm-spy), when javac and jar exist.
# No generated file is committed.
#
# Installed: libwham_lcmtypes in the libdir, the headers (generated ones and
# wham_msg.h) in include/wham/lcmtypes, a pkg-config file wham-lcmtypes.pc,
# the target wham::lcmtypes in wham's CMake package, the Python package in
# share/wham/python/wham, the jar as share/java/wham_types.jar and the .lcm
# definitions in share/wham/lcmtypes.

set(WHAM_LCM_TYPES config contact subgoal plan trajectory command state status scene)

set(_lcm_files)
set(_c_out)
set(_py_out ${CMAKE_CURRENT_BINARY_DIR}/python/wham/__init__.py)
set(_java_src)
foreach(_t ${WHAM_LCM_TYPES})
  list(APPEND _lcm_files ${CMAKE_CURRENT_SOURCE_DIR}/wham_${_t}_t.lcm)
  list(APPEND _c_out ${CMAKE_CURRENT_BINARY_DIR}/c/wham_${_t}_t.c
                     ${CMAKE_CURRENT_BINARY_DIR}/c/wham_${_t}_t.h)
  list(APPEND _py_out ${CMAKE_CURRENT_BINARY_DIR}/python/wham/${_t}_t.py)
  list(APPEND _java_src ${CMAKE_CURRENT_BINARY_DIR}/java/wham/${_t}_t.java)
endforeach()

# lcm-gen 1.3.1 exits 0 even when it fails and does not create its output
# directory: remove old outputs, create the directory, then check that every
# expected file appeared.
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.cmake)

add_custom_command(
  OUTPUT ${_c_out}
  COMMAND ${CMAKE_COMMAND} -E rm -f ${_c_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/c
  COMMAND ${LCM_GEN} -c --c-no-pubsub --c-cpath ${CMAKE_CURRENT_BINARY_DIR}/c
          --c-hpath ${CMAKE_CURRENT_BINARY_DIR}/c ${_lcm_files}
  COMMAND ${CMAKE_COMMAND} "-DFILES=${_c_out}" -P ${_check}
  DEPENDS ${_lcm_files} ${_check}
  COMMENT "lcm-gen: C sources of the wham types"
  VERBATIM)

add_library(wham_lcmtypes ${_c_out} wham_msg.c)
add_library(wham::lcmtypes ALIAS wham_lcmtypes)
# lcm-gen 1.3.1 writes helpers with parameters they do not use.
set_source_files_properties(${_c_out} PROPERTIES COMPILE_OPTIONS "-Wno-unused-parameter")
# In the tree the headers are included by their names ("wham_msg.h");
# installed, as <wham/lcmtypes/wham_msg.h>.
target_include_directories(wham_lcmtypes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/c> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The generated code includes <lcm/lcm_coretypes.h> only (--c-no-pubsub):
# no liblcm to link, only its header.
target_include_directories(wham_lcmtypes SYSTEM PUBLIC "$<BUILD_INTERFACE:${LCM_INCLUDE_DIRS}>")
target_link_libraries(wham_lcmtypes PUBLIC wham)
set_target_properties(wham_lcmtypes PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                      EXPORT_NAME lcmtypes)

install(TARGETS wham_lcmtypes EXPORT whamTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(_c_headers)
foreach(_t ${WHAM_LCM_TYPES})
  list(APPEND _c_headers ${CMAKE_CURRENT_BINARY_DIR}/c/wham_${_t}_t.h)
endforeach()
install(FILES ${_c_headers} wham_msg.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wham/lcmtypes)
install(FILES ${_lcm_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/wham/lcmtypes)
file(RELATIVE_PATH WHAM_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(wham-lcmtypes.pc.in ${CMAKE_CURRENT_BINARY_DIR}/wham-lcmtypes.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wham-lcmtypes.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

add_custom_command(
  OUTPUT ${_py_out}
  COMMAND ${CMAKE_COMMAND} -E rm -f ${_py_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/python
  COMMAND ${LCM_GEN} -p --ppath ${CMAKE_CURRENT_BINARY_DIR}/python ${_lcm_files}
  COMMAND ${CMAKE_COMMAND} "-DFILES=${_py_out}" -P ${_check}
  DEPENDS ${_lcm_files} ${_check}
  COMMENT "lcm-gen: Python modules of the wham types"
  VERBATIM)
add_custom_target(wham_lcmtypes_python ALL DEPENDS ${_py_out})
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python/wham DESTINATION ${CMAKE_INSTALL_DATADIR}/wham/python
        FILES_MATCHING PATTERN "*.py")
set(WHAM_LCMTYPES_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/python PARENT_SCOPE)
set(WHAM_LCM_TYPES ${WHAM_LCM_TYPES} PARENT_SCOPE)

find_package(Java COMPONENTS Development QUIET)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
  set(_jar ${CMAKE_CURRENT_BINARY_DIR}/wham_types.jar)
  set(_classes ${CMAKE_CURRENT_BINARY_DIR}/java-classes)
  add_custom_command(
    OUTPUT ${_jar}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/java ${_classes} ${_jar}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/java ${_classes}
    COMMAND ${LCM_GEN} -j --jpath ${CMAKE_CURRENT_BINARY_DIR}/java ${_lcm_files}
    COMMAND ${CMAKE_COMMAND} "-DFILES=${_java_src}" -P ${_check}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${_classes} ${_java_src}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${_jar} -C ${_classes} wham
    DEPENDS ${_lcm_files} ${_check}
    COMMENT "lcm-gen + javac: wham_types.jar for lcm-spy"
    VERBATIM)
  add_custom_target(wham_lcmtypes_java ALL DEPENDS ${_jar})
  install(FILES ${_jar} DESTINATION ${CMAKE_INSTALL_DATADIR}/java)
else()
  message(STATUS "wham: javac, jar or lcm.jar not found; wham_types.jar is not built")
endif()
