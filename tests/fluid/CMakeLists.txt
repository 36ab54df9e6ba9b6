# fluid tests (see ../CMakeLists.txt for the helpers)
# The vans solver as a library, no DDS: each test one physical or numerical fact.
foreach(t vans_channel_test vans_still_water_test vans_porous_test vans_cavity_test
        vans_boundaries_test vans_column_test
        vans_stiff_drag_test vans_sphere_les_test vans_stretched_grid_test
        vans_sphere_interpolated_test pressure_solver_test)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE coflux_fluid GTest::gtest_main)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR})
  coflux_discover_tests(${t} DISCOVERY_TIMEOUT 30)
endforeach()
