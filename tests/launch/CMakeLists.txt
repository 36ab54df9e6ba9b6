# Tests of the launcher's tools: coflux study (units, and end to end) and coflux plot.

add_executable(study_units_test study_units_test.cpp)
target_link_libraries(study_units_test PRIVATE coflux_study GTest::gtest_main)
coflux_discover_tests(study_units_test)

add_executable(default_scene_test default_scene_test.cpp)
target_link_libraries(default_scene_test PRIVATE coflux_default_scene GTest::gtest_main)
target_compile_definitions(default_scene_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}")
coflux_discover_tests(default_scene_test)

# Real runs over DDS on loopback, then the tools on their output.
foreach(t plot_test study_test side_tools_test cli_test)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE coflux_process coflux_h5 nlohmann_json::nlohmann_json GTest::gtest_main)
  target_include_directories(${t} PRIVATE ${COFLUX_SOURCE_DIR})
  target_compile_definitions(${t} PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                          COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(${t} coflux coupler fluid_node dem_node dem_eval)
  target_compile_definitions(${t} PRIVATE COFLUX_VERSION="${PROJECT_VERSION}")
  coflux_discover_tests(${t} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
                       DISCOVERY_TIMEOUT 30)
endforeach()

# coflux_plot.py's fluidization analysis and reference curves, on a made-up recording with known
# answers (Debian's python3 with h5py and matplotlib, as the launcher runs it).
add_test(NAME plot_sweep_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_sweep_test.py)
set_tests_properties(plot_sweep_test PROPERTIES ENVIRONMENT "COFLUX_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
# sphere_front.py's verdict on the sphere's fronts (coflux against OpenFOAM), on made-up CSVs.
add_test(NAME sphere_front_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sphere_front_test.py)
