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
  sphere_target.cpp checkerboard_target.cpp  # survey target detection (issue 4.3)
  target_alignment.cpp
  target_matching.cpp
  voxel_map.cpp
  adaptive_threshold.cpp deskew.cpp lidar_odometry.cpp local_map.cpp odometry_fusion.cpp pose_graph.cpp  # LiDAR odometry (issue 3.4)
)
add_library(georeg::registration ALIAS georeg_registration)
target_include_directories(georeg_registration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(georeg_registration PUBLIC georeg::io Eigen3::Eigen PRIVATE nanoflann::nanoflann OpenMP::OpenMP_CXX)
# Ceres for the target adjustment (target_alignment.cpp, its only user).
find_package(Ceres REQUIRED)
target_link_libraries(georeg_registration PRIVATE Ceres::ceres)
# OpenCV (no CMake config shipped by the distro packages) for checkerboard_target.cpp only.
find_path(GEOREG_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(GEOREG_OPENCV_CORE opencv_core REQUIRED)
find_library(GEOREG_OPENCV_IMGPROC opencv_imgproc REQUIRED)
target_include_directories(georeg_registration PRIVATE ${GEOREG_OPENCV_INCLUDE})
target_link_libraries(georeg_registration PRIVATE ${GEOREG_OPENCV_CORE} ${GEOREG_OPENCV_IMGPROC})
# The FPFH pair-feature loop vectorises only if sqrt need not set errno (its inputs are >= 0).
set_source_files_properties(fpfh.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
