# Examples of libwham used from C. In the wham tree they are built against
# the library target; installed (share/doc/wham/examples) this file builds
# them on its own against an installed wham:
#   cmake -S /usr/share/doc/wham/examples -B build && cmake --build build
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.18)
  project(wham_examples C)
  find_package(wham REQUIRED)
endif()

add_executable(plan_and_simulate plan_and_simulate.c)
target_link_libraries(plan_and_simulate PRIVATE wham::wham)

if(NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  include(GNUInstallDirs)
  install(FILES plan_and_simulate.c CMakeLists.txt DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
endif()
