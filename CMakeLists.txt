cmake_minimum_required(VERSION 3.20)
project(georeg VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GEOREG_NATIVE "Compile with -march=native (not portable)" OFF)
option(GEOREG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GEOREG_BUILD_BENCH "Build bench/ (needs PCL and Open3D)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(GEOREG_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# georeg_precompile(target): the library's precompiled header of core/precompiled.hpp (Eigen and
# the standard library), so its files do not each parse them again.
function(georeg_precompile target)
  target_precompile_headers(${target} PRIVATE ${PROJECT_SOURCE_DIR}/core/precompiled.hpp)
endfunction()

# Headers are included from the repository root: "registration/fine/registration.hpp".
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(trajectory)
add_subdirectory(registration)
add_subdirectory(pipeline)
add_subdirectory(apps)

if(GEOREG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GEOREG_BUILD_BENCH)
  add_subdirectory(bench)
endif()
