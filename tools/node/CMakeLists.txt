# wham_node: process plumbing that every wham process and the process tests
# link (LCM URL, signals, heartbeat, publishing, logging, the logger's logic).
add_library(wham_node STATIC wham_node.c wham_logger.c wham_convert.c)
target_include_directories(wham_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wham_node PUBLIC wham wham_lcmtypes wham_cli PkgConfig::LCM m)
