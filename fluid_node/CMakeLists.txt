# The fluid models as a library (no DDS), and fluid_node, which binds one to the bus. OBJECT
# library so that every self-registered model is linked.
add_library(coflux_fluid OBJECT
  fluid_model.cpp
  pressure_drop_probe.cpp
  scene_check.cpp
  models/reservoir.cpp
  models/vans/boundaries.cpp
  models/vans/pressure_solver_cg.cpp
  models/vans/pressure_solver_multigrid.cpp
  models/vans/vans_solver.cpp
  models/vans/vans_projection.cpp
  models/vans/effects/advection.cpp
  models/vans/effects/gravity.cpp
  models/vans/effects/immersed_sphere.cpp
  models/vans/effects/particle_coupling.cpp
  models/vans/effects/smagorinsky.cpp
  models/vans/effects/viscosity.cpp
  models/vans/vans_checkpoint.cpp
  checkpoint.cpp
)
target_include_directories(coflux_fluid PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(coflux_fluid PUBLIC coflux_common coflux_h5 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX spdlog::spdlog)

add_executable(fluid_node main.cpp fluid_node.cpp)
target_link_libraries(fluid_node PRIVATE coflux_fluid coflux_participant)
