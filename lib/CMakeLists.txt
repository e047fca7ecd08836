# libwham: the C core. One source file per module; linalg.cpp is the only C++.
add_library(wham
  src/status.c
  src/geom.c
  src/linalg.cpp
  src/lcp.c
  src/lcp_io.c
)
# the pivoting loops of the LCP solver gain from vectorization
set_source_files_properties(src/lcp.c PROPERTIES COMPILE_OPTIONS "-O3")
add_library(wham::wham ALIAS wham)
target_include_directories(wham
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(wham
  PRIVATE Eigen3::Eigen PkgConfig::NLOPT PkgConfig::YAML ${SUITESPARSE_LIBRARIES}
  PUBLIC m)
