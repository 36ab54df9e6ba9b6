# The participant library: a side of a run on the bus (participant.hpp), on nothing of either
# solver. fluid_node and the examples are written on it.
add_library(coflux_participant STATIC participant.cpp side_main.cpp)
target_include_directories(coflux_participant PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(coflux_participant PUBLIC coflux_runtime coflux_common coflux_h5 nlohmann_json::nlohmann_json)
