# The launcher (`coflux run`, `coflux replay`), the recording reader and replay_node.

add_library(coflux_recording STATIC recording.cpp)
target_include_directories(coflux_recording PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(coflux_recording PUBLIC coflux_h5 coflux_msgs)

# replay_node: stands in for fluid_node or dem_node with a recorded run.
add_executable(replay_node replay_main.cpp replay_node.cpp)
target_link_libraries(replay_node PRIVATE coflux_recording coflux_participant nlohmann_json::nlohmann_json)

# coflux study: variants, Pareto front, tables (a library for its unit tests); Python plot helpers.
add_library(coflux_study STATIC study.cpp study_results.cpp study_variants.cpp pareto.cpp python_helper.cpp)
target_include_directories(coflux_study PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(coflux_study PRIVATE COFLUX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(coflux_study PUBLIC coflux_process nlohmann_json::nlohmann_json)

add_executable(coflux main.cpp run_launcher.cpp side_scene_check.cpp replay_launcher.cpp plot_command.cpp study_command.cpp)
target_compile_definitions(coflux PRIVATE COFLUX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(coflux PRIVATE coflux_study coflux_process coflux_recording coflux_runtime coflux_common CLI11::CLI11 nlohmann_json::nlohmann_json)
# The loopback DDS configuration travels with the binaries.
configure_file(cyclonedds-loopback.xml ${CMAKE_BINARY_DIR}/bin/cyclonedds-loopback.xml COPYONLY)
