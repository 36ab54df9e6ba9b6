# fluid_node/solver: the fluid models as a library, on no DDS header (docs/architecture.md).
# Every source under solver/ is in it, so a new style (fluid model, fluid effect, pressure solver)
# is one new file and no CMake line. It is an OBJECT library so that the linker keeps every
# self-registered style.
file(GLOB_RECURSE COFLUX_FLUID_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/solver/*.cpp)
add_library(coflux_fluid OBJECT ${COFLUX_FLUID_SOURCES})
target_include_directories(coflux_fluid PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(coflux_fluid PUBLIC coflux_common coflux_h5 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX spdlog::spdlog)
coflux_forbid_dds(coflux_fluid)

# fluid_node/node: the node that binds one model to the bus.
add_executable(fluid_node node/main.cpp node/fluid_node.cpp)
target_link_libraries(fluid_node PRIVATE coflux_fluid coflux_participant)
