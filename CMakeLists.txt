cmake_minimum_required(VERSION 3.18)
project(wham VERSION 0.1.0 LANGUAGES C CXX)

# Build options live here, at the top level only.
option(WHAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WHAM_BUILD_TESTS "Build the Check test suites" ON)
option(WHAM_BUILD_BENCH "Build the benchmarks under tests/bench" ON)
option(WHAM_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(BUILD_SHARED_LIBS "Build libwham as a shared library" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra)
add_compile_definitions(_POSIX_C_SOURCE=200809L)

if(WHAM_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WHAM_FUZZ needs clang: CC=clang CXX=clang++ cmake -DWHAM_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(WHAM_SANITIZE ON)
endif()

if(WHAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # A Debug build under the sanitizers is optimized a little (-O1, as the
  # sanitizers' own documentation advises): at -O0 the suite took about 47
  # minutes with fewer planner seeds and scenes, at -O1 7-11 with all.
  add_compile_options($<$<CONFIG:Debug>:-O1>)
endif()

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)

# SuiteSparse 5.x on Debian ships no CMake package: find KLU and its parts.
find_path(SUITESPARSE_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(_ss klu amd colamd btf suitesparseconfig)
  find_library(SUITESPARSE_${_ss}_LIBRARY ${_ss} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${_ss}_LIBRARY})
endforeach()

# Debian's lcm-gen (1.3.1, the same release as liblcm): a newer lcm-gen that
# a Python package may have put first on PATH writes other code.
find_program(LCM_GEN lcm-gen PATHS /usr/bin NO_DEFAULT_PATH)
find_program(LCM_GEN lcm-gen REQUIRED)

add_subdirectory(lib)
add_subdirectory(lcmtypes)
add_subdirectory(tools)
add_subdirectory(examples)

if(WHAM_BUILD_TESTS)
  enable_testing()
  pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)
  add_subdirectory(tests)
endif()

install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wham/scenes FILES_MATCHING PATTERN "*.yaml")

# The API reference (doxygen from Debian): target `docs`; with tests, a test
# that fails on any doxygen warning.
find_program(DOXYGEN doxygen)
if(DOXYGEN)
  set(WHAM_DOCS_OUT ${PROJECT_BINARY_DIR}/docs/api)
  configure_file(docs/api/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E make_directory ${WHAM_DOCS_OUT}
    COMMAND ${DOXYGEN} ${PROJECT_BINARY_DIR}/docs/Doxyfile
    COMMENT "doxygen: the API reference in ${WHAM_DOCS_OUT}/html"
    VERBATIM)
  if(WHAM_BUILD_TESTS)
    add_test(NAME docs_no_warnings
             COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN} -DDOXYFILE=${PROJECT_BINARY_DIR}/docs/Doxyfile
                     -DOUT=${WHAM_DOCS_OUT} -P ${PROJECT_SOURCE_DIR}/docs/api/check_docs.cmake)
  endif()
else()
  message(STATUS "wham: doxygen not found; no target docs")
endif()
