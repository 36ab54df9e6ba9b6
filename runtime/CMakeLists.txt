# The node runtime every process of a run shares: the command line, logging and allocator set-up,
# the scene's arrival, a node's link to the coupler (handshake, commands, liveliness), the record
# copies, and the child processes the launcher, tests and benchmarks start.
add_library(coflux_runtime STATIC node_link.cpp node_options.cpp local_process.cpp)
target_include_directories(coflux_runtime PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(coflux_runtime PUBLIC coflux_msgs coflux_common CLI11::CLI11 spdlog::spdlog)

add_library(coflux_process STATIC child_process.cpp)
target_include_directories(coflux_process PUBLIC ${CMAKE_SOURCE_DIR})
