# Programs outside the wham tree, built against an installed copy through
# find_package(wham). Used by the install test.
cmake_minimum_required(VERSION 3.18)
project(wham_outside C)
find_package(wham REQUIRED)
add_executable(outside main.c)
target_link_libraries(outside PRIVATE wham::wham)
add_executable(outside-msg msg.c)
target_link_libraries(outside-msg PRIVATE wham::lcmtypes)
