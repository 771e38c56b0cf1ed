add_library(georeg_pipeline
  scene.cpp
  scene_primitives.cpp
  simulate_scanner.cpp
  simulate_scene.cpp
  simulate_targets.cpp
  registration_report.cpp
  demo.cpp
  sensor_calibration.cpp
  planar_run.cpp
  sensor_streams.cpp
  trajectory_config.cpp
  georeference.cpp scanner_calibration.cpp
  boresight_calibration.cpp
)
add_library(georeg::pipeline ALIAS georeg_pipeline)
target_include_directories(georeg_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(georeg_pipeline PUBLIC georeg::io georeg::registration georeg::trajectory nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
find_package(Ceres REQUIRED)
target_link_libraries(georeg_pipeline PRIVATE Ceres::ceres)  # boresight_calibration.cpp only
# The demo runs the shipped example configuration (examples/comma2k19.yaml) from the source tree.
target_compile_definitions(georeg_pipeline PRIVATE GEOREG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
