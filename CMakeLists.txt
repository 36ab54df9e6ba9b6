cmake_minimum_required(VERSION 3.22)
project(coflux LANGUAGES C CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

# The solvers' hot loops (the contact pairs above all) run about 15% faster with the instruction
# set of the machine that builds them (AVX2 and FMA on x86-64): the DEM against LIGGGHTS
# (bench/dem_vs_liggghts.sh) measured 7.3e6 particle-steps/s generic, 8.5e6 native. Results stay
# deterministic for a build and thread count; a record replays bit for bit on the build that made
# it. Building binaries for other machines: -DCOFLUX_ARCH=x86-64-v2 (or "" for the compiler's
# default).
set(COFLUX_ARCH "native" CACHE STRING "-march= of every target (empty: the compiler's default)")
if(COFLUX_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=${COFLUX_ARCH}" COFLUX_HAS_MARCH)
  if(COFLUX_HAS_MARCH)
    add_compile_options("-march=${COFLUX_ARCH}")
  else()
    message(WARNING "the compiler refuses -march=${COFLUX_ARCH}: building for its default")
  endif()
endif()

option(COFLUX_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
if(COFLUX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CycloneDDS REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenMP REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# Every program in one folder, so the launcher finds the nodes beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Where the launcher and the tests find the DDS configuration and the scenes.
set(COFLUX_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# A solver library is built on no header of the bus: coflux_forbid_dds(target) puts a header
# ahead of the real ones for each name below that stops the compile with the reason, so a solver
# file that includes one fails the build (docs/architecture.md, "The parts and their floors").
function(coflux_forbid_dds target)
  target_include_directories(${target} BEFORE PRIVATE ${CMAKE_SOURCE_DIR}/cmake/forbidden_in_solvers)
endfunction()

add_subdirectory(common)
add_subdirectory(msgs)
add_subdirectory(runtime)
add_subdirectory(participant)
add_subdirectory(fluid_node)
add_subdirectory(dem_node)
add_subdirectory(liggghts_node)
add_subdirectory(saturne_node)
add_subdirectory(coupler)
add_subdirectory(launch)
add_subdirectory(bench)
add_subdirectory(examples)

enable_testing()
add_subdirectory(tests)
