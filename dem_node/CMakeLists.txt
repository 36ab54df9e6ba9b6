# dem_node/solver: the particle solver as a library, on no DDS header (docs/architecture.md).
# Every source under solver/ is in it, so a new style (drag law, contact model, porosity model,
# effect) is one new file and no CMake line. It is an OBJECT library so that the linker keeps
# every self-registered style.
file(GLOB_RECURSE COFLUX_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/solver/*.cpp)
add_library(coflux_dem OBJECT ${COFLUX_DEM_SOURCES})
target_include_directories(coflux_dem PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(coflux_dem PUBLIC coflux_common coflux_h5 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX spdlog::spdlog)
coflux_forbid_dds(coflux_dem)

# dem_node/node: the node that binds the solver to the bus.
add_executable(dem_node node/main.cpp node/dem_node.cpp)
target_link_libraries(dem_node PRIVATE coflux_dem coflux_participant)

# dem_eval (`coflux eval`): the DEM library's formulas for the plots, so they have no copy of
# their own.
add_executable(dem_eval node/eval_main.cpp node/formula_eval.cpp)
target_link_libraries(dem_eval PRIVATE coflux_dem CLI11::CLI11)
