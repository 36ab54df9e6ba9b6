# The wire contract (coflux.idl) and the bus wrapper, the only code that includes dds.h.
idlc_generate(TARGET coflux_wire_idl FILES coflux.idl)

add_library(coflux_msgs STATIC bus.cpp validate.cpp)
target_include_directories(coflux_msgs PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(coflux_msgs PRIVATE coflux_wire_idl CycloneDDS::ddsc)
target_sources(coflux_msgs PRIVATE node_link.cpp local_process.cpp)
target_link_libraries(coflux_msgs PUBLIC spdlog::spdlog)
target_sources(coflux_msgs PRIVATE node_options.cpp)
target_link_libraries(coflux_msgs PUBLIC coflux_common CLI11::CLI11)
