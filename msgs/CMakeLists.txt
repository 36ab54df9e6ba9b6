# The wire: the contract (coflux.idl, messages.hpp), the bus wrapper and the checks every received
# sample passes. The only code that includes dds.h (docs/protocol.md).
idlc_generate(TARGET coflux_wire_idl FILES coflux.idl)

add_library(coflux_msgs STATIC bus.cpp validate.cpp)
target_include_directories(coflux_msgs PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(coflux_msgs PRIVATE coflux_wire_idl CycloneDDS::ddsc)
target_link_libraries(coflux_msgs PUBLIC coflux_common spdlog::spdlog)
