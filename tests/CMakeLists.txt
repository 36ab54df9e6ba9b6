include(GoogleTest)

# Every test binary's tests, each named as GoogleTest names it (a parameterized test by its
# generated name, not followed by a dump of the parameter's bytes).
function(coflux_discover_tests target)
  gtest_discover_tests(${target} NO_PRETTY_VALUES ${ARGN})
endfunction()

# Unit tests: the libraries alone, no DDS.
# The scene loader: loading and getters, canonical text and hash, error messages.
foreach(t scene_load_test scene_canonical_test scene_errors_test)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE coflux_common GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}")
  coflux_discover_tests(${t})
endforeach()

add_executable(column_cells_test column_cells_test.cpp)
target_link_libraries(column_cells_test PRIVATE coflux_common GTest::gtest_main)
coflux_discover_tests(column_cells_test)

add_executable(sample_validation_test sample_validation_test.cpp)
target_link_libraries(sample_validation_test PRIVATE coflux_msgs GTest::gtest_main)
coflux_discover_tests(sample_validation_test)

add_executable(cell_span_test cell_span_test.cpp)
# The wire layer is private to msgs/; this test reaches into it to see what crosses the bus.
target_link_libraries(cell_span_test PRIVATE coflux_msgs coflux_wire_idl CycloneDDS::ddsc GTest::gtest_main)
coflux_discover_tests(cell_span_test)

# The bus's waits over real DDS, in one process.
add_executable(bus_wait_test bus_wait_test.cpp)
target_link_libraries(bus_wait_test PRIVATE coflux_msgs GTest::gtest_main)
coflux_discover_tests(bus_wait_test PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml")

add_executable(dem_solver_test dem_solver_test.cpp)
target_link_libraries(dem_solver_test PRIVATE coflux_dem coflux_process GTest::gtest_main)
target_compile_definitions(dem_solver_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                                   COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
coflux_discover_tests(dem_solver_test)

# Integration tests: the real launcher and nodes over DDS on loopback. Each test starts its own
# processes in its own run id, so ctest may run them in parallel.
foreach(t settling_sphere_test run_failures_test concurrent_runs_test)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE coflux_process nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                          COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(${t} coflux coupler fluid_node dem_node)
  coflux_discover_tests(${t} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
                       DISCOVERY_TIMEOUT 30)
endforeach()

# Each area keeps its own tests in its own folder.
add_subdirectory(dem)
add_subdirectory(fluid)
add_subdirectory(intruder)
add_subdirectory(coupler)
add_subdirectory(launch)
add_subdirectory(bed)
add_subdirectory(liggghts)
add_subdirectory(saturne)

# The house's floors: which part may include which (docs/architecture.md).
add_test(NAME Layering.EveryIncludeKeepsToItsFloor
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/layering_test.py ${COFLUX_SOURCE_DIR})
# The build step that collects the scene keys the styles declare beside their code.
add_test(NAME Layering.StyleKeysAreCollectedWholeFromCodeNotFromComments
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/collect_scene_keys_test.py)
add_test(NAME Layering.EveryDocumentReferenceResolves
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/doc_links_test.py ${COFLUX_SOURCE_DIR})
