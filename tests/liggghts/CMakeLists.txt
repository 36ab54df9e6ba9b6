# The LIGGGHTS side (liggghts_node/): its particle half against real LIGGGHTS, no DDS.
add_executable(liggghts_bed_test liggghts_bed_test.cpp)
target_link_libraries(liggghts_bed_test PRIVATE coflux_liggghts coflux_dem GTest::gtest)
coflux_discover_tests(liggghts_bed_test DISCOVERY_TIMEOUT 30)

# The LIGGGHTS side over DDS, with the real launcher, coupler and fluid_node.
add_executable(liggghts_side_test liggghts_side_test.cpp)
target_link_libraries(liggghts_side_test PRIVATE coflux_process nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(liggghts_side_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                                      COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(liggghts_side_test coflux coupler fluid_node dem_node liggghts_node)
coflux_discover_tests(liggghts_side_test PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
                      DISCOVERY_TIMEOUT 30)
