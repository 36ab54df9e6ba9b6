# The launcher (`coflux run`), and the child-process helper it shares with the tests.
add_library(coflux_process STATIC child_process.cpp)
target_include_directories(coflux_process PUBLIC ${CMAKE_SOURCE_DIR})

add_executable(coflux main.cpp run_launcher.cpp)
target_compile_definitions(coflux PRIVATE COFLUX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(coflux PRIVATE coflux_process coflux_common coflux_dem coflux_fluid CLI11::CLI11 nlohmann_json::nlohmann_json)
# The loopback DDS configuration travels with the binaries.
configure_file(cyclonedds-loopback.xml ${CMAKE_BINARY_DIR}/bin/cyclonedds-loopback.xml COPYONLY)
