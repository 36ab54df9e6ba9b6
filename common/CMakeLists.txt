# coflux_common: code every node shares, starting with the scene loader.

# The repository root (== CMAKE_SOURCE_DIR in the coflux build), taken relative to this folder so
# the library also builds when coflux itself is a subproject.
get_filename_component(COFLUX_REPO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

add_library(coflux_common STATIC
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
)
target_include_directories(coflux_common PUBLIC ${COFLUX_REPO_DIR})
target_link_libraries(coflux_common PUBLIC tomlplusplus::tomlplusplus Eigen3::Eigen)
target_compile_features(coflux_common PUBLIC cxx_std_20)
add_subdirectory(h5)
