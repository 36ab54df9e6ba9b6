include(GoogleTest)

# Unit tests: the libraries alone, no DDS.
add_executable(scene_test scene_test.cpp)
target_link_libraries(scene_test PRIVATE coflux_common GTest::gtest_main)
target_compile_definitions(scene_test PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}")
gtest_discover_tests(scene_test)
