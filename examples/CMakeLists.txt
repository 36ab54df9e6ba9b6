# Sides of a run that coflux's own solvers are not, written on the participant library alone.
add_executable(single_particle_dem single_particle_dem.cpp)
target_link_libraries(single_particle_dem PRIVATE coflux_participant)
