find_package(GTest REQUIRED)
include(GoogleTest)

# Real data is read from GEOREG_DATA (default ../shared/data from the repository root).
if(DEFINED ENV{GEOREG_DATA})
  set(GEOREG_DATA_DIR $ENV{GEOREG_DATA})
else()
  get_filename_component(GEOREG_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
endif()

# Paths for the tests (data, sources, the georeg binary) in one generated header.
set(GEOREG_BIN_PATH "$<TARGET_FILE:georeg>")
set(GEOREG_TEST_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(support/test_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/test_config.hpp.gen @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/support/test_config.hpp
     INPUT ${CMAKE_CURRENT_BINARY_DIR}/test_config.hpp.gen)

# One precompiled header for every test file: gtest, Eigen and the standard headers they share.
# The test targets compile with identical flags (no per-target definitions), so one PCH serves all.
# The test files themselves compile at -O1: their work is in the libraries (built -O3), and without
# -ffast-math the optimisation level changes no floating-point result, only the build time.
set(GEOREG_TEST_COMPILE_OPTIONS -O1)
add_library(georeg_test_pch OBJECT support/precompiled.cpp)
target_link_libraries(georeg_test_pch PRIVATE GTest::gtest Eigen3::Eigen)
target_compile_options(georeg_test_pch PRIVATE ${GEOREG_TEST_COMPILE_OPTIONS})
target_precompile_headers(georeg_test_pch PRIVATE support/precompiled.hpp)

# georeg_add_test(name SOURCES sources... LIBS libs...) — one GoogleTest executable, registered with
# CTest test by test.
function(georeg_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${GEOREG_TEST_GENERATED})
  target_compile_options(${name} PRIVATE ${GEOREG_TEST_COMPILE_OPTIONS})
  target_precompile_headers(${name} REUSE_FROM georeg_test_pch)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "GEOREG_DATA=${GEOREG_DATA_DIR}")
endfunction()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
add_subdirectory(registration)
add_subdirectory(trajectory)
add_subdirectory(cli)
add_subdirectory(pipeline)

# libFuzzer targets for the io point-cloud readers: Clang only, off by default, not run in CI
# (docs/fuzzing.md).
option(GEOREG_FUZZ "Build the libFuzzer targets in tests/fuzz (needs Clang)" OFF)
if(GEOREG_FUZZ)
  add_subdirectory(fuzz)
endif()

# The folder layers of docs/design.md hold for every include of the product code.
add_test(NAME Layout.IncludesPointDownTheLayersOfDesignMd
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.cmake)
