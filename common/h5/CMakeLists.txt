# coflux_h5: the RAII wrapper over HDF5's C API (serial), used by the run record and its replay.
find_package(HDF5 REQUIRED COMPONENTS C)
add_library(coflux_h5 STATIC file.cpp dataset.cpp checkpoint_file.cpp)
target_include_directories(coflux_h5 PUBLIC ${COFLUX_REPO_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(coflux_h5 PUBLIC ${HDF5_DEFINITIONS})
target_link_libraries(coflux_h5 PUBLIC ${HDF5_C_LIBRARIES} Eigen3::Eigen)
target_compile_features(coflux_h5 PUBLIC cxx_std_20)
