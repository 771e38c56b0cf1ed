# georeg_bench_las: memory and speed figures (bench_las.cpp): a streaming LAS write and
# read of 1e8 points with peak RSS per phase, georeferencing throughput per thread, and PCL's
# binary PCD read of the same points as the reference. EXCLUDE_FROM_ALL like every bench target.
# PCL (common + io only) stays in peer_pcl_pcd.cpp; without it the PCL column is skipped.
find_package(Threads REQUIRED)
add_executable(georeg_bench_las EXCLUDE_FROM_ALL ${CMAKE_CURRENT_LIST_DIR}/bench_las.cpp)
target_link_libraries(georeg_bench_las PRIVATE georeg::pipeline georeg::io georeg::trajectory Threads::Threads)

set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)  # see bench/CMakeLists.txt: Debian's VTK config fails here
find_package(PCL 1.13 QUIET COMPONENTS common io)
if(PCL_FOUND)
  target_sources(georeg_bench_las PRIVATE ${CMAKE_CURRENT_LIST_DIR}/peer_pcl_pcd.cpp)
  target_compile_definitions(georeg_bench_las PRIVATE GEOREG_BENCH_HAVE_PCL=1)
  target_link_libraries(georeg_bench_las PRIVATE ${PCL_LIBRARIES})
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/peer_pcl_pcd.cpp PROPERTIES
    COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-array-bounds")
else()
  message(STATUS "bench/las.cmake: PCL 1.13 (common, io) not found, georeg_bench_las runs without the PCL column")
endif()
