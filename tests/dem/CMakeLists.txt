# dem tests (see ../CMakeLists.txt for the helpers): the DEM library alone, no DDS.
foreach(t contact_collision_test rolling_friction_test saffman_lift_test neighbour_list_test drag_laws_test porosity_models_test nscd_test
          initial_state_test pour_test periodic_test)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE coflux_dem GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}")
  gtest_discover_tests(${t})
endforeach()
