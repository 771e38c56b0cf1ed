# The jobs users run, each one entry point that the CLI, the demo and the tests call: georeferencing,
# trajectory runs, sensor calibration, registration with its report, the demo.
add_subdirectory(simulation)

add_library(georeg_pipeline
  boresight_calibration.cpp
  demo.cpp
  georeference.cpp
  planar_run.cpp
  registration_report.cpp
  scanner_calibration.cpp
  sensor_calibration.cpp
  sensor_streams.cpp
  trajectory_config.cpp
)
add_library(georeg::pipeline ALIAS georeg_pipeline)
target_include_directories(georeg_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(georeg_pipeline
  PUBLIC georeg::simulation georeg::targets georeg::registration georeg::trajectory georeg::io georeg::core
         nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
find_package(Ceres REQUIRED)
target_link_libraries(georeg_pipeline PRIVATE Ceres::ceres)  # boresight_calibration.cpp only
# The demo runs the shipped example configuration (examples/comma2k19.yaml) from the source tree.
target_compile_definitions(georeg_pipeline PRIVATE GEOREG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
