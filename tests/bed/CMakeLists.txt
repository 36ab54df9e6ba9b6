# Fluidized-bed figures and the scenes that use them: the probes alone (no DDS), then real runs.
foreach(t bed_figures_test porosity_feedback_test)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE coflux_dem coflux_fluid GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}")
  coflux_discover_tests(${t})
endforeach()

# The real launcher, coupler, fluid_node and dem_node over DDS on loopback.
foreach(t fluidized_bed_test effects_called_test hard_cases_test wide_bed_test
          packed_bed_test binary_bed_test pour_column_test exchange_timing_test)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE coflux_process coflux_h5 nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                          COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(${t} coflux coupler fluid_node dem_node)
  coflux_discover_tests(${t}
    PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
               DISCOVERY_TIMEOUT 30 TIMEOUT 600)
endforeach()
