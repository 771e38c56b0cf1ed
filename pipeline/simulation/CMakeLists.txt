# Every simulator in one library that tests, bench and demo share: reference paths and their
# GNSS / IMU / odometer readings, INS filter inputs, the street scene, the multi-beam and TLS
# scanners that ray-cast it, survey targets, seeded random poses. Exact truth by construction.
add_library(georeg_simulation
  ins_simulation.cpp
  scene.cpp
  scene_primitives.cpp
  simulate.cpp
  simulate_path.cpp
  simulate_scanner.cpp
  simulate_scene.cpp
  simulate_sensors.cpp
  simulate_targets.cpp
)
add_library(georeg::simulation ALIAS georeg_simulation)
target_include_directories(georeg_simulation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(georeg_simulation PUBLIC georeg::trajectory georeg::io georeg::core Eigen3::Eigen)
