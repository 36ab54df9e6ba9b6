# dem tests (see ../CMakeLists.txt for the helpers): the DEM library alone, no DDS.
foreach(t contact_collision_test rolling_friction_test saffman_lift_test neighbour_list_test drag_laws_test porosity_models_test nscd_test
          initial_state_test pour_test periodic_test disc_test viscous_damping_test thread_count_test
          exchanged_fields_test polydisperse_test insertion_test drag_relaxation_test nscd_disc_test
          drag_balance_test)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE coflux_dem GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}")
  if(t STREQUAL "pour_test")
    # One thread: ctest runs two tests at once on two cores, and an OpenMP team spinning for a core
    # another test holds made each pour six times slower (180 s instead of 45 s).
    coflux_discover_tests(${t} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 600)
  else()
    coflux_discover_tests(${t})
  endif()
endforeach()
