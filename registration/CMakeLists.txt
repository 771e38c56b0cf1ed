add_library(georeg_registration
  covariance.cpp
  kdtree.cpp
  ndt_map.cpp
  preprocess.cpp
  registration.cpp
  registration_result.cpp
  stability.cpp
  voxel_map.cpp
)
add_library(georeg::registration ALIAS georeg_registration)
target_include_directories(georeg_registration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(georeg_registration PUBLIC georeg::io Eigen3::Eigen PRIVATE nanoflann::nanoflann OpenMP::OpenMP_CXX)
