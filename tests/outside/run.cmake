# Install the build tree into a private prefix, check that everything a user
# needs is there, then build and run programs against it, each twice:
# through find_package(wham) and through pkg-config.
#   outside      (main.c)   libwham: load a scene, find its contacts
#   outside-msg  (msg.c)    libwham_lcmtypes: a state_t encoded and decoded
#                           again, the encoding then decoded by Python with
#                           the installed module
#   plan_and_simulate       the installed example, built from share/doc/wham/examples
# (No ';' in the Python snippets: run_ok passes its command through a list.)
# -DBUILD_DIR, -DSRC_DIR, -DSCENE, -DWORK, -DSANITIZE (a sanitized libwham
# needs a sanitized program), -DEXPECT_JAR (the build made the jar).
set(_san "")
if(SANITIZE)
  set(_san -fsanitize=address,undefined)
endif()
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
set(P ${WORK}/prefix)

# what a user looks for, where Debian puts it
file(GLOB _libdir LIST_DIRECTORIES true ${P}/lib ${P}/lib64 ${P}/lib/*-linux-gnu)
set(_need include/wham/scene.h include/wham/lcmtypes/wham_msg.h include/wham/lcmtypes/wham_state_t.h
          include/wham/lcmtypes/wham_trajectory_t.h share/wham/python/wham/__init__.py
          share/wham/python/wham/state_t.py share/wham/lcmtypes/wham_state_t.lcm
          share/wham/scenes/paper_hexagon.yaml share/doc/wham/examples/plan_and_simulate.c
          share/doc/wham/examples/CMakeLists.txt bin/wham-run bin/wham-plant)
if(EXPECT_JAR)
  list(APPEND _need share/java/wham_types.jar)
endif()
foreach(_f ${_need})
  if(NOT EXISTS ${P}/${_f})
    message(FATAL_ERROR "not installed: ${_f}")
  endif()
endforeach()
foreach(_l wham wham_lcmtypes)
  file(GLOB_RECURSE _so ${P}/lib*/lib${_l}.so)
  if(NOT _so)
    message(FATAL_ERROR "not installed: lib${_l}.so")
  endif()
endforeach()
file(GLOB_RECURSE _pcs ${P}/*/wham-lcmtypes.pc)
if(NOT _pcs)
  message(FATAL_ERROR "not installed: wham-lcmtypes.pc")
endif()

function(run_ok what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "${what} failed: ${rc}\n${out}\n${err}")
  endif()
  set(OUT "${out}" PARENT_SCOPE)
endfunction()

# ---- find_package(wham) ----
run_ok("configuring against find_package(wham)"
       ${CMAKE_COMMAND} -S ${SRC_DIR} -B ${WORK}/cm -DCMAKE_PREFIX_PATH=${P} "-DCMAKE_C_FLAGS=${_san}")
run_ok("building against find_package(wham)" ${CMAKE_COMMAND} --build ${WORK}/cm)
run_ok("outside (find_package)" ${WORK}/cm/outside ${SCENE})
message(STATUS "find_package: ${OUT}")
run_ok("outside-msg (find_package)" ${WORK}/cm/outside-msg ${SCENE} ${WORK}/state.bin)
set(c_line "${OUT}")
message(STATUS "find_package: ${OUT}")
run_ok("configuring the installed example"
       ${CMAKE_COMMAND} -S ${P}/share/doc/wham/examples -B ${WORK}/ex -DCMAKE_PREFIX_PATH=${P} "-DCMAKE_C_FLAGS=${_san}")
run_ok("building the installed example" ${CMAKE_COMMAND} --build ${WORK}/ex)
run_ok("the installed example (find_package)" ${WORK}/ex/plan_and_simulate ${P}/share/wham/scenes/paper_hexagon.yaml)
if(NOT OUT MATCHES "plan: found" OR NOT OUT MATCHES "goal: (reached|NOT reached)")
  message(FATAL_ERROR "the installed example printed:\n${OUT}")
endif()
set(ex_out "${OUT}")
message(STATUS "installed example:\n${OUT}")

# ---- Python, with the installed module only ----
find_program(PY python3)
if(PY)
  set(ENV{PYTHONPATH} ${P}/share/wham/python)
  run_ok("python3 with the installed wham module" ${PY} -c
         "import sys, wham\ns = wham.state_t.decode(open(sys.argv[1], 'rb').read())\nprint('%d %d %r' % (s.tick, s.num_contacts, s.q.x))"
         ${WORK}/state.bin)
  string(STRIP "${OUT}" py)
  string(REGEX MATCH "tick ([0-9]+), ([0-9]+) contacts, x ([^,]+)," _m "${c_line}")
  set(c_vals "${CMAKE_MATCH_1} ${CMAKE_MATCH_2} ${CMAKE_MATCH_3}")
  # Python's repr and C's %.17g may spell the same double differently
  execute_process(COMMAND ${PY} -c "import sys\na = sys.argv[1].split()\nb = sys.argv[2].split()\nsys.exit(not (a[:2] == b[:2] and float(a[2]) == float(b[2])))"
                  "${py}" "${c_vals}" RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "Python read '${py}' where C wrote '${c_vals}'")
  endif()
  message(STATUS "python3: ${py}")
  unset(ENV{PYTHONPATH})
endif()

# ---- pkg-config ----
get_filename_component(_pcdir "${_pcs}" DIRECTORY)
set(ENV{PKG_CONFIG_PATH} "${_pcdir}")
function(pc_build pkg src exe)
  execute_process(COMMAND pkg-config --cflags --libs ${pkg} OUTPUT_VARIABLE flags RESULT_VARIABLE rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc)
    message(FATAL_ERROR "pkg-config does not know ${pkg}")
  endif()
  separate_arguments(flags UNIX_COMMAND "${flags}")
  execute_process(COMMAND cc -std=c11 ${_san} ${src} -o ${exe} ${flags} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "building ${src} with pkg-config ${pkg} failed:\n${err}")
  endif()
  string(REGEX MATCH "-L([^ ;]+)" _l "${flags}")
  set(ENV{LD_LIBRARY_PATH} "${CMAKE_MATCH_1}")
endfunction()
pc_build(wham ${SRC_DIR}/main.c ${WORK}/outside-pc)
run_ok("outside (pkg-config)" ${WORK}/outside-pc ${SCENE})
message(STATUS "pkg-config: ${OUT}")
pc_build(wham-lcmtypes ${SRC_DIR}/msg.c ${WORK}/outside-msg-pc)
run_ok("outside-msg (pkg-config)" ${WORK}/outside-msg-pc ${SCENE} ${WORK}/state-pc.bin)
message(STATUS "pkg-config: ${OUT}")
pc_build(wham ${P}/share/doc/wham/examples/plan_and_simulate.c ${WORK}/example-pc)
run_ok("the installed example (pkg-config)" ${WORK}/example-pc ${P}/share/wham/scenes/paper_hexagon.yaml)
if(NOT OUT STREQUAL ex_out)
  message(FATAL_ERROR "the example built with pkg-config printed otherwise:\n${OUT}")
endif()
message(STATUS "pkg-config: the example printed the same")
