# liggghts_node: the particle side with LIGGGHTS (Debian liggghts, libliggghts-dev,
# libopenmpi-dev; launch/setup.sh installs them) moving the beads, docs/liggghts.md.
find_package(MPI REQUIRED COMPONENTS CXX)
find_path(COFLUX_LIGGGHTS_INCLUDE liggghts/library.h)
find_library(COFLUX_LIGGGHTS_LIBRARY liggghts)
if(NOT COFLUX_LIGGGHTS_INCLUDE OR NOT COFLUX_LIGGGHTS_LIBRARY)
  message(FATAL_ERROR "LIGGGHTS's library is missing: run launch/setup.sh (it installs the Debian "
                      "packages liggghts, libliggghts-dev and libopenmpi-dev)")
endif()

# liggghts_node/solver: LIGGGHTS behind its library interface and the scene's LIGGGHTS input, on no
# DDS header.
file(GLOB_RECURSE COFLUX_LIGGGHTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/solver/*.cpp)
add_library(coflux_liggghts OBJECT ${COFLUX_LIGGGHTS_SOURCES})
target_include_directories(coflux_liggghts PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(coflux_liggghts SYSTEM PUBLIC ${COFLUX_LIGGGHTS_INCLUDE})
target_link_libraries(coflux_liggghts PUBLIC coflux_dem ${COFLUX_LIGGGHTS_LIBRARY} MPI::MPI_CXX)
coflux_forbid_dds(coflux_liggghts)

add_executable(liggghts_node node/main.cpp node/liggghts_node.cpp)
# coflux_dem directly, so that the linker keeps its self-registered styles.
target_link_libraries(liggghts_node PRIVATE coflux_liggghts coflux_dem coflux_participant)
