# coflux_common: code every node shares, starting with the scene loader.

# The repository root (== CMAKE_SOURCE_DIR in the coflux build), taken relative to this folder so
# the library also builds when coflux itself is a subproject.
get_filename_component(COFLUX_REPO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

# The keys each style declares beside its code (common/scene_keys.hpp), collected from the solver
# folders into the one schema every process reads, whether it links the style or not.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(COFLUX_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
file(GLOB_RECURSE COFLUX_STYLE_SOURCES CONFIGURE_DEPENDS
     ${COFLUX_REPO_DIR}/fluid_node/solver/*.cpp ${COFLUX_REPO_DIR}/dem_node/solver/*.cpp
     ${COFLUX_REPO_DIR}/liggghts_node/solver/*.cpp)
set(COFLUX_STYLE_KEYS ${COFLUX_GENERATED_DIR}/common/style_scene_keys.inc)
add_custom_command(
  OUTPUT ${COFLUX_STYLE_KEYS}
  COMMAND Python3::Interpreter ${COFLUX_REPO_DIR}/cmake/collect_scene_keys.py ${COFLUX_REPO_DIR}
          ${COFLUX_STYLE_KEYS} ${COFLUX_STYLE_SOURCES}
  DEPENDS ${COFLUX_REPO_DIR}/cmake/collect_scene_keys.py ${COFLUX_STYLE_SOURCES}
  COMMENT "Collecting the scene keys the styles declare")

add_library(coflux_common STATIC
  ${COFLUX_STYLE_KEYS}
  schema/style_keys.cpp
  scene.cpp
  scene_loader.cpp
  scene_value_checker.cpp
  scene_canonical.cpp
  scene_messages.cpp
  scene_suggestions.cpp
  scene_syntax_error.cpp
  exchanged_fields.cpp
  scene_schema.cpp
  schema/run_keys.cpp
  schema/fluid_keys.cpp
  schema/dem_keys.cpp
  schema/output_keys.cpp
  plateaus.cpp
  min_fluidization.cpp
  column_cells.cpp
  graded_axis.cpp
  bed_correlations.cpp
  atomic_file.cpp
  bead_sizes.cpp
  initial_bed_porosity.cpp
)
target_include_directories(coflux_common PUBLIC ${COFLUX_REPO_DIR} PRIVATE ${COFLUX_GENERATED_DIR})
target_link_libraries(coflux_common PUBLIC tomlplusplus::tomlplusplus Eigen3::Eigen)
target_compile_features(coflux_common PUBLIC cxx_std_20)
add_subdirectory(h5)
