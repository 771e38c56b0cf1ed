add_library(georeg_registration
  coarse_registration.cpp
  covariance.cpp
  feature_matching.cpp
  fpfh.cpp
  gnc_tls.cpp
  kdtree.cpp
  max_clique.cpp
  ndt_map.cpp
  preprocess.cpp
  ransac.cpp
  registration.cpp
  registration_result.cpp
  rigid_fit.cpp
  robust_global.cpp
  stability.cpp
  voxel_map.cpp
)
add_library(georeg::registration ALIAS georeg_registration)
target_include_directories(georeg_registration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(georeg_registration PUBLIC georeg::io Eigen3::Eigen PRIVATE nanoflann::nanoflann OpenMP::OpenMP_CXX)
