# Survey targets: sphere and checkerboard detection, the target adjustment and matching without ids.
# Ceres for the adjustment (target_alignment.cpp); OpenCV for the checkerboard corners.
add_library(georeg_targets
  checkerboard_target.cpp
  sphere_target.cpp
  target_alignment.cpp
  target_matching.cpp
)
add_library(georeg::targets ALIAS georeg_targets)
target_include_directories(georeg_targets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(georeg_targets PUBLIC georeg::registration georeg::io georeg::core Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX)
find_package(Ceres REQUIRED)
target_link_libraries(georeg_targets PRIVATE Ceres::ceres)
# OpenCV (no CMake config shipped by the distro packages): found by path.
find_path(GEOREG_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(GEOREG_OPENCV_CORE opencv_core REQUIRED)
find_library(GEOREG_OPENCV_IMGPROC opencv_imgproc REQUIRED)
target_include_directories(georeg_targets PRIVATE ${GEOREG_OPENCV_INCLUDE})
target_link_libraries(georeg_targets PRIVATE ${GEOREG_OPENCV_CORE} ${GEOREG_OPENCV_IMGPROC})
