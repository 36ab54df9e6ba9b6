# Benchmarks: programs that print figures (never timed tests).
add_executable(exchange_bench exchange_bench.cpp)
target_link_libraries(exchange_bench PRIVATE coflux_msgs CLI11::CLI11)

# The vans fluid step: cells per second with the CG and the multigrid pressure paths.
add_executable(fluid_step_bench fluid_step_bench.cpp)
target_link_libraries(fluid_step_bench PRIVATE coflux_fluid CLI11::CLI11)

# DEM contact pipeline throughput (dem_node library, no DDS).
add_executable(dem_contacts_bench dem_contacts_bench.cpp)
target_link_libraries(dem_contacts_bench PRIVATE coflux_dem CLI11::CLI11 OpenMP::OpenMP_CXX)
