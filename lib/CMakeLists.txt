# libwham: the C core. One source file per module; linalg.cpp is the only C++.
add_library(wham
  src/status.c
  src/alloc.c
  src/geom.c
  src/scene.c
  src/contact.c
  src/rng.c
  src/plan.c
  src/plan_motion.c
  src/linalg.cpp
  src/nlopt_qp.c
  src/statics.c
  src/lcp.c
  src/lcp_io.c
  src/dynamics.c
  src/sim.c
  src/traj.c
)
# the pivoting loops of the LCP solver gain from vectorization; the ratio
# test's maxima and minimum are simd reductions (exact for numbers in any
# order; -fopenmp-simd reads only the simd pragmas, no OpenMP runtime)
if(CMAKE_C_COMPILER_ID MATCHES "Clang")
  # clang says so where it cannot vectorize one (under the fuzzers' coverage
  # instrumentation); the loop is right either way
  set_source_files_properties(src/lcp.c PROPERTIES COMPILE_OPTIONS "-O3;-fopenmp-simd;-Wno-pass-failed")
elseif(CMAKE_C_COMPILER_ID MATCHES "GNU")
  # jump targets and loops on 32-byte boundaries: 2-4 % off the n = 16
  # solves here (the same instructions; the decoders fetch 32-byte blocks)
  set_source_files_properties(src/lcp.c PROPERTIES COMPILE_OPTIONS "-O3;-fopenmp-simd;-falign-jumps=32;-falign-loops=32")
else()
  set_source_files_properties(src/lcp.c PROPERTIES COMPILE_OPTIONS "-O3")
endif()
add_library(wham::wham ALIAS wham)
target_include_directories(wham
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(wham
  PRIVATE Eigen3::Eigen PkgConfig::NLOPT PkgConfig::YAML ${SUITESPARSE_LIBRARIES}
  PUBLIC m)
set_target_properties(wham PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# Install: the library, its public headers, a pkg-config file and a CMake
# package (find_package(wham) gives wham::wham).
install(TARGETS wham EXPORT whamTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/wham DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT whamTargets NAMESPACE wham:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wham)
include(CMakePackageConfigHelpers)
configure_package_config_file(whamConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/whamConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wham)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/whamConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/whamConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/whamConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wham)
# The .pc file finds its prefix from its own place, so an installed tree can move.
file(RELATIVE_PATH WHAM_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(wham.pc.in ${CMAKE_CURRENT_BINARY_DIR}/wham.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wham.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
