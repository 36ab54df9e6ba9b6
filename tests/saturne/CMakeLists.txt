# The code_Saturne fluid side (saturne_node/): its case writer alone, and real code_Saturne over DDS
# with the real launcher, coupler and dem_node.
add_executable(saturne_case_test saturne_case_test.cpp)
target_link_libraries(saturne_case_test PRIVATE coflux_saturne coflux_fluid GTest::gtest_main)
coflux_discover_tests(saturne_case_test)

add_executable(saturne_side_test saturne_side_test.cpp)
target_link_libraries(saturne_side_test PRIVATE coflux_process coflux_h5 nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(saturne_side_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                                     COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(saturne_side_test coflux coupler saturne_node dem_node)
coflux_discover_tests(saturne_side_test PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
                      TIMEOUT 900 DISCOVERY_TIMEOUT 30)
