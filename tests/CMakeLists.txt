find_package(GTest REQUIRED)
include(GoogleTest)

# Real data is read from GEOREG_DATA (default ../shared/data from the repository root).
if(DEFINED ENV{GEOREG_DATA})
  set(GEOREG_DATA_DIR $ENV{GEOREG_DATA})
else()
  get_filename_component(GEOREG_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
endif()

# georeg_add_test(name sources... LIBS libs...) — one GoogleTest executable, registered with CTest.
function(georeg_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    GEOREG_DATA_DEFAULT="${GEOREG_DATA_DIR}"
    GEOREG_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data"
    GEOREG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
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
