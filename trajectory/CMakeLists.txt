# Trajectory estimation (sensor ingest, geodesy, filters) arrives with the trajectory issues;
# the target exists now so the module graph of DESIGN.md is in place.
add_library(georeg_trajectory INTERFACE)
add_library(georeg::trajectory ALIAS georeg_trajectory)
target_include_directories(georeg_trajectory INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(georeg_trajectory INTERFACE georeg::io Eigen3::Eigen)
