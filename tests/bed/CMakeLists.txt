# Fluidized-bed figures: the probes alone (no DDS), then the default scene end to end.
add_executable(bed_figures_test bed_figures_test.cpp)
target_link_libraries(bed_figures_test PRIVATE coflux_dem coflux_fluid GTest::gtest_main)
gtest_discover_tests(bed_figures_test)

add_executable(fluidized_bed_test fluidized_bed_test.cpp)
target_link_libraries(fluidized_bed_test PRIVATE coflux_process nlohmann_json::nlohmann_json
                                                 GTest::gtest_main)
target_compile_definitions(fluidized_bed_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                                      COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(fluidized_bed_test coflux coupler fluid_node dem_node)
gtest_discover_tests(fluidized_bed_test
  PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
             DISCOVERY_TIMEOUT 30 TIMEOUT 600)

add_executable(porosity_feedback_test porosity_feedback_test.cpp)
target_link_libraries(porosity_feedback_test PRIVATE coflux_dem GTest::gtest_main)
target_compile_definitions(porosity_feedback_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}")
gtest_discover_tests(porosity_feedback_test)

add_executable(effects_called_test effects_called_test.cpp)
target_link_libraries(effects_called_test PRIVATE coflux_process nlohmann_json::nlohmann_json
                                                  GTest::gtest_main)
target_compile_definitions(effects_called_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                                       COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(effects_called_test coflux coupler fluid_node dem_node)
gtest_discover_tests(effects_called_test
  PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
             DISCOVERY_TIMEOUT 30)

add_executable(hard_cases_test hard_cases_test.cpp)
target_link_libraries(hard_cases_test PRIVATE coflux_process nlohmann_json::nlohmann_json
                                              GTest::gtest_main)
target_compile_definitions(hard_cases_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                                   COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(hard_cases_test coflux coupler fluid_node dem_node)
gtest_discover_tests(hard_cases_test
  PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
             DISCOVERY_TIMEOUT 30 TIMEOUT 300)
