# Fuzz targets. Each target is one file defining LLVMFuzzerTestOneInput.
#  - Always: a replay driver per target runs its corpus (the shipped files
#    plus tests/fuzz/corpus/<target>, which keeps every input that once
#    failed) as a ctest, so the sanitizer build replays it.
#  - With -DWHAM_FUZZ=ON and clang: real libFuzzer binaries fuzz_<target>
#    (see tools/fuzz.sh).

# wham_add_fuzz(NAME SOURCE CORPUS_DIRS... [LIBS ...])
function(wham_add_fuzz name source)
  cmake_parse_arguments(F "" "" "LIBS;CORPUS" ${ARGN})
  set(_dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  foreach(_d ${F_CORPUS})
    if(EXISTS ${_d})
      list(APPEND _dirs ${_d})
    endif()
  endforeach()
  add_executable(replay_${name} ${source} replay_main.c)
  target_link_libraries(replay_${name} PRIVATE wham ${F_LIBS})
  add_test(NAME fuzz_corpus_${name}
           COMMAND replay_${name} ${_dirs})
  if(WHAM_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_link_libraries(fuzz_${name} PRIVATE wham ${F_LIBS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

wham_add_fuzz(scene fuzz_scene.c
  CORPUS ${PROJECT_SOURCE_DIR}/scenes ${CMAKE_CURRENT_SOURCE_DIR}/../data/scenes)

wham_add_fuzz(lcp_text fuzz_lcp_text.c
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/../data/lcp/text_sample.lcp)
wham_add_fuzz(lcp_siconos fuzz_lcp_siconos.c
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/../data/lcp ${CMAKE_CURRENT_SOURCE_DIR}/../data/mlcp)
wham_add_fuzz(msg fuzz_msg.c LIBS wham_lcmtypes)
wham_add_fuzz(log fuzz_log.c LIBS wham_replay)

# The generator of the msg and log seeds (tests/fuzz/corpus/{msg,log} were
# made with it); fuzz_seeds regenerates them and replays the fresh ones.
add_executable(make_seeds make_seeds.c ../run_log.c)
target_link_libraries(make_seeds PRIVATE wham wham_node)
target_include_directories(make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME fuzz_seeds
         COMMAND ${CMAKE_COMMAND} -DMAKE_SEEDS=$<TARGET_FILE:make_seeds>
                 -DREPLAY_MSG=$<TARGET_FILE:replay_msg> -DREPLAY_LOG=$<TARGET_FILE:replay_log>
                 -DSCENE=${PROJECT_SOURCE_DIR}/scenes/paper_hexagon.yaml
                 -DDIR=${CMAKE_CURRENT_BINARY_DIR}/fresh_seeds
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/seeds_replay.cmake)
