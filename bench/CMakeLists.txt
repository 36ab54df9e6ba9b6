# Benchmarks: programs that print figures (never timed tests).
add_executable(exchange_bench exchange_bench.cpp)
target_link_libraries(exchange_bench PRIVATE coflux_runtime CLI11::CLI11)

# The vans fluid step: cells per second with the CG and the multigrid pressure paths.
add_executable(fluid_step_bench fluid_step_bench.cpp)
target_link_libraries(fluid_step_bench PRIVATE coflux_fluid CLI11::CLI11)

# DEM contact pipeline throughput (dem_node library, no DDS).
add_executable(dem_contacts_bench dem_contacts_bench.cpp)
target_link_libraries(dem_contacts_bench PRIVATE coflux_dem CLI11::CLI11 OpenMP::OpenMP_CXX)

# The settled 20,000-bead column bed, for bench/dem_vs_liggghts.sh (dem_node library, no DDS).
add_executable(dem_settled_bed_bench dem_settled_bed_bench.cpp)
target_link_libraries(dem_settled_bed_bench PRIVATE coflux_dem CLI11::CLI11 OpenMP::OpenMP_CXX)

# The share of a coupled run's wall time outside the two solvers (issue 5): runs coflux run.
add_executable(coupling_overhead coupling_overhead.cpp)
target_link_libraries(coupling_overhead PRIVATE coflux_process CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(coupling_overhead PRIVATE COFLUX_SOURCE_DIR="${COFLUX_SOURCE_DIR}")

# The immersed sphere's drag, vans alone: C_D as it settles and the wall time of a variant.
add_executable(sphere_drag_bench sphere_drag_bench.cpp)
target_link_libraries(sphere_drag_bench PRIVATE coflux_fluid CLI11::CLI11)

# NSCD's pour of 5,000 beads into the 42.3 mm column: Gauss-Seidel sweeps per step and wall time.
add_executable(nscd_pour_bench nscd_pour_bench.cpp)
target_link_libraries(nscd_pour_bench PRIVATE coflux_dem CLI11::CLI11 OpenMP::OpenMP_CXX)
