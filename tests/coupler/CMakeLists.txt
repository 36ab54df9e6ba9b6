# coupler tests (see ../CMakeLists.txt for the helpers)

# Unit tests, no DDS.
add_executable(h5_wrapper_test h5_wrapper_test.cpp)
target_link_libraries(h5_wrapper_test PRIVATE coflux_h5 GTest::gtest_main)
coflux_discover_tests(h5_wrapper_test)

add_executable(semi_implicit_solver_test semi_implicit_solver_test.cpp)
target_link_libraries(semi_implicit_solver_test PRIVATE coflux_dem GTest::gtest_main)
target_compile_definitions(semi_implicit_solver_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}")
coflux_discover_tests(semi_implicit_solver_test)


# How the coupler judges a lapsed node on its own host (no DDS).
add_executable(local_process_test local_process_test.cpp)
target_link_libraries(local_process_test PRIVATE coflux_runtime GTest::gtest_main)
coflux_discover_tests(local_process_test)

# The solvers' checkpoint state: save, restore, continue bit for bit (no DDS).
add_executable(checkpoint_state_test checkpoint_state_test.cpp)
target_link_libraries(checkpoint_state_test PRIVATE coflux_dem coflux_fluid GTest::gtest_main)
target_compile_definitions(checkpoint_state_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}")
coflux_discover_tests(checkpoint_state_test)

# Integration tests: the real launcher, coupler, nodes and replay_node over DDS on loopback.
foreach(t record_test replay_test schemes_test faults_test fault_suite_test checks_test scene_from_bus_test netns_test resume_test)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE coflux_process coflux_h5 nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                          COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(${t} coflux coupler fluid_node dem_node liggghts_node replay_node intruder)
  # The fault tests time how soon a stopped or killed node is noticed; they run alone, so that a
  # neighbouring test cannot starve the very processes whose lease they time.
  set(serial FALSE)
  if(t STREQUAL "faults_test" OR t STREQUAL "fault_suite_test" OR t STREQUAL "resume_test")
    set(serial TRUE)
  endif()
  coflux_discover_tests(${t} PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
                       RUN_SERIAL ${serial} DISCOVERY_TIMEOUT 30)
endforeach()

add_executable(bounded_worker_test bounded_worker_test.cpp)
target_link_libraries(bounded_worker_test PRIVATE coflux_common GTest::gtest_main)
coflux_discover_tests(bounded_worker_test)

# The momentum audit's own test: a fluid_node that drops a known share of the particles' force.
add_executable(leaky_fluid_node leaky_fluid_node.cpp ${CMAKE_SOURCE_DIR}/fluid_node/node/fluid_node.cpp)
target_link_libraries(leaky_fluid_node PRIVATE coflux_fluid coflux_participant)
target_compile_definitions(leaky_fluid_node PRIVATE COFLUX_DROPPED_SHARE=1e-3)
add_executable(audit_test audit_test.cpp)
target_link_libraries(audit_test PRIVATE coflux_process coflux_h5 nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(audit_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                              COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(audit_test coflux coupler fluid_node dem_node leaky_fluid_node)
coflux_discover_tests(audit_test PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
                     DISCOVERY_TIMEOUT 30)

# A side written on the participant library alone (examples/) against the real coupler.
add_executable(example_side_test example_side_test.cpp)
target_link_libraries(example_side_test PRIVATE coflux_process coflux_h5 nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(example_side_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                                     COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(example_side_test coflux coupler fluid_node single_particle_dem)
coflux_discover_tests(example_side_test PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
                     DISCOVERY_TIMEOUT 30)

# A side of an older protocol, refused at the handshake.
add_executable(old_protocol_node old_protocol_node.cpp)
target_link_libraries(old_protocol_node PRIVATE coflux_participant)
add_executable(protocol_version_test protocol_version_test.cpp)
target_link_libraries(protocol_version_test PRIVATE coflux_process nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(protocol_version_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}"
                                                         COFLUX_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(protocol_version_test coflux coupler fluid_node old_protocol_node)
coflux_discover_tests(protocol_version_test PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${COFLUX_SOURCE_DIR}/launch/cyclonedds-loopback.xml"
                     DISCOVERY_TIMEOUT 30)

# The fault suite asks the kernel whether each process of a run is gone.
target_link_libraries(fault_suite_test PRIVATE coflux_runtime)

# The outputs as ParaView and meshio open them, headless, with Debian's python3-paraview and
# python3-meshio (launch/setup.sh).
add_test(NAME Record.ParaViewAndMeshioReadTheOutputs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output_readers_test.py
                 ${CMAKE_BINARY_DIR}/bin ${COFLUX_SOURCE_DIR})
