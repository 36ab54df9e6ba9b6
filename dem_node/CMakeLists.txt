# The particle solver as a library (no DDS), and dem_node, which binds it to the bus. The solver
# is an OBJECT library so that every self-registered effect and drag law is linked.
add_library(coflux_dem OBJECT
  dem_solver.cpp
  bed_figures.cpp
  coupling_weights.cpp
  scene_check.cpp
  initial_state.cpp
  plane_of_motion.cpp
  bed_file.cpp
  effects/gravity.cpp
  effects/pressure_gradient.cpp
  effects/drag.cpp
  effects/virtual_mass.cpp
  effects/viscous_damping.cpp
  effects/saffman_lift.cpp
  cell_vorticity.cpp
  drag_laws/paper.cpp
  drag_laws/di_felice.cpp
  drag_laws/wen_yu.cpp
  drag_laws/gidaspow.cpp
  drag_laws/beetstra.cpp
  porosity_models/centre.cpp
  porosity_models/divided.cpp
  porosity_models/kernel.cpp
  neighbour_list.cpp
  walls.cpp
  contacts.cpp
  nscd.cpp
  contact_models/linear_spring_dashpot.cpp
  contact_models/hertz_mindlin.cpp
  checkpoint.cpp
)
target_include_directories(coflux_dem PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(coflux_dem PUBLIC coflux_common coflux_h5 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX spdlog::spdlog)

add_executable(dem_node main.cpp dem_node.cpp)
target_link_libraries(dem_node PRIVATE coflux_dem coflux_participant)
