# georeg_bench_coarse: coarse solvers vs PCL SampleConsensusPrerejective and
# Open3D RANSAC / FGR on the same features. Included from bench/CMakeLists.txt after its PCL and
# Open3D check, so PCL_LIBRARIES and Open3D::Open3D exist here; EXCLUDE_FROM_ALL as georeg_bench.
add_executable(georeg_bench_coarse EXCLUDE_FROM_ALL
  bench_coarse.cpp
  peer_pcl_coarse.cpp
  peer_open3d_coarse.cpp
)
target_compile_definitions(georeg_bench_coarse PRIVATE GEOREG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(georeg_bench_coarse PRIVATE
  georeg::registration georeg::io CLI11::CLI11 OpenMP::OpenMP_CXX ${PCL_LIBRARIES} Open3D::Open3D)
# The same GCC 12 false positives inside PCL-inlined Eigen code as peer_pcl.cpp (see CMakeLists.txt).
set_source_files_properties(peer_pcl_coarse.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-array-bounds")
