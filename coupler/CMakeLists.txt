add_library(coflux_coupler STATIC coupler.cpp step_protocol.cpp node_liveness.cpp record_pacing.cpp run_checks.cpp
                                  progress_report.cpp run_summary.cpp recorder.cpp xdmf_writer.cpp vtk_writer.cpp
                                  checkpoint.cpp)
target_include_directories(coflux_coupler PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(coflux_coupler PUBLIC coflux_runtime coflux_common coflux_h5 nlohmann_json::nlohmann_json)

add_executable(coupler main.cpp)
target_link_libraries(coupler PRIVATE coflux_coupler)
