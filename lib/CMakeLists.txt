# libwham: the C core. One source file per module; linalg.cpp is the only C++.
add_library(wham
  src/status.c
  src/geom.c
  src/scene.c
  src/contact.c
  src/rng.c
  src/plan.c
  src/plan_motion.c
  src/linalg.cpp
  src/nlopt_qp.c
  src/statics.c
)
add_library(wham::wham ALIAS wham)
target_include_directories(wham
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(wham
  PRIVATE Eigen3::Eigen PkgConfig::NLOPT PkgConfig::YAML ${SUITESPARSE_LIBRARIES}
  PUBLIC m)
