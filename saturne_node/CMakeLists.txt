# saturne_node: the fluid side with code_Saturne solving the fluid (Debian code-saturne and
# code-saturne-include, gfortran, openmpi-bin; launch/setup.sh installs them), docs/saturne.md.
# The case's user sources (case/) are compiled by code_saturne itself when a run starts.

# saturne_node/solver: the case writer and the link, on no DDS header.
file(GLOB_RECURSE COFLUX_SATURNE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/solver/*.cpp)
add_library(coflux_saturne OBJECT ${COFLUX_SATURNE_SOURCES})
target_include_directories(coflux_saturne PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(coflux_saturne PRIVATE
                           COFLUX_SATURNE_SOURCES="${CMAKE_CURRENT_SOURCE_DIR}/case")
target_link_libraries(coflux_saturne PUBLIC coflux_fluid coflux_common)
coflux_forbid_dds(coflux_saturne)

add_executable(saturne_node node/main.cpp node/saturne_node.cpp)
target_link_libraries(saturne_node PRIVATE coflux_saturne coflux_fluid coflux_participant coflux_process)
