# Trajectory estimation: geodesy now; sensor ingest, synchronisation and filters arrive with the
# trajectory issues.

# GeographicLib: a source install ships a CMake config with the GeographicLib::GeographicLib target;
# Debian's libgeographiclib-dev ships only a Find module outside CMake's module path
# (/usr/share/cmake/geographiclib), so fall back to finding header and library directly.
find_package(GeographicLib 2 CONFIG QUIET)
if(NOT TARGET GeographicLib::GeographicLib)
  find_path(GeographicLib_INCLUDE_DIR GeographicLib/UTMUPS.hpp REQUIRED)
  find_library(GeographicLib_LIBRARY NAMES GeographicLib REQUIRED)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION ${GeographicLib_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${GeographicLib_INCLUDE_DIR})
  message(STATUS "GeographicLib: ${GeographicLib_LIBRARY}")
endif()

add_library(georeg_trajectory
  baseline_calibration.cpp
  earth_model.cpp
  evaluate.cpp
  geodesy.cpp
  interval_statistics.cpp
  interpolation.cpp
  ins_filter.cpp
  ins_simulation.cpp
  ins_output.cpp
  ins_smoother.cpp
  ins_state.cpp
  kalman_update.cpp
  variance_components.cpp
  latency.cpp
  navigation_solution.cpp
  npy.cpp
  planar_filter.cpp
  planar_models.cpp
  pose_trajectory_io.cpp
  rts_smoother.cpp
  simulate.cpp simulate_path.cpp simulate_sensors.cpp
  strapdown.cpp
  time_checks.cpp
  time_series.cpp
  update_test_log.cpp
)
add_library(georeg::trajectory ALIAS georeg_trajectory)
target_include_directories(georeg_trajectory PUBLIC ${PROJECT_SOURCE_DIR})
# GeographicLib is PUBLIC: the module is built on it (DESIGN.md), and tests check against it.
target_link_libraries(georeg_trajectory PUBLIC georeg::io Eigen3::Eigen GeographicLib::GeographicLib)
