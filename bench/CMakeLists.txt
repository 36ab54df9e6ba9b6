# Benchmarks: programs that print figures (never timed tests).
add_executable(exchange_bench exchange_bench.cpp)
target_link_libraries(exchange_bench PRIVATE coflux_msgs CLI11::CLI11)
