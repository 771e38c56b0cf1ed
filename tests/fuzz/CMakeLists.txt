# libFuzzer targets for the point-cloud readers in io/ (see docs/fuzzing.md). Configured only with
# -DGEOREG_FUZZ=ON (tests/CMakeLists.txt), in a build directory of its own, with Clang.

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR
    "GEOREG_FUZZ=ON needs Clang with libFuzzer (-fsanitize=fuzzer), but the C++ compiler is "
    "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a separate build directory with "
    "-DCMAKE_CXX_COMPILER=/usr/bin/clang++ (Debian: the libFuzzer runtime is in libclang-rt-14-dev), "
    "or turn GEOREG_FUZZ off.")
endif()

set(GEOREG_FUZZ_SANITIZERS "address,undefined" CACHE STRING "Sanitizers the fuzz targets are built with, besides fuzzer")
set(_fuzz_flags -fsanitize=${GEOREG_FUZZ_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

# Fail here, with a clear message, if the libFuzzer runtime is missing (rather than at link time).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,${GEOREG_FUZZ_SANITIZERS}")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer,${GEOREG_FUZZ_SANITIZERS}")
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]] GEOREG_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT GEOREG_HAVE_LIBFUZZER)
  message(FATAL_ERROR
    "GEOREG_FUZZ=ON: ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer,${GEOREG_FUZZ_SANITIZERS}. "
    "Install the compiler-rt runtimes (Debian: libclang-rt-14-dev for clang 14).")
endif()

# The io library again, instrumented (coverage for libFuzzer, ASan, UBSan), from georeg_io's own
# source list, so the rest of this build (and georeg_io itself) stays uninstrumented.
get_target_property(_io_sources georeg_io SOURCES)
get_target_property(_io_dir georeg_io SOURCE_DIR)
set(_io_fuzz_sources)
foreach(src IN LISTS _io_sources)
  if(IS_ABSOLUTE "${src}")
    list(APPEND _io_fuzz_sources "${src}")
  else()
    list(APPEND _io_fuzz_sources "${_io_dir}/${src}")
  endif()
endforeach()
add_library(georeg_io_fuzz STATIC ${_io_fuzz_sources})
target_include_directories(georeg_io_fuzz PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(georeg_io_fuzz PUBLIC Eigen3::Eigen yaml-cpp)
target_compile_options(georeg_io_fuzz PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_flags})

# Seed corpora (make_seed_corpus.sh): tests/data/io (bad input) + tests/fuzz/corpus (tiny valid files).
set(GEOREG_FUZZ_SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds)
set(_seed_dirs ${PROJECT_SOURCE_DIR}/tests/data/io ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
file(GLOB _seed_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/io/* ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*)
add_custom_command(
  OUTPUT ${GEOREG_FUZZ_SEEDS}/stamp
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/make_seed_corpus.sh ${GEOREG_FUZZ_SEEDS} ${_seed_dirs}
  COMMAND ${CMAKE_COMMAND} -E touch ${GEOREG_FUZZ_SEEDS}/stamp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/make_seed_corpus.sh ${_seed_files}
  COMMENT "Building the fuzz seed corpora in ${GEOREG_FUZZ_SEEDS}"
  VERBATIM)
add_custom_target(fuzz_seed_corpus ALL DEPENDS ${GEOREG_FUZZ_SEEDS}/stamp)

# georeg_add_fuzzer(name source seed_subdir): one libFuzzer executable, and CTest tests that replay
# its seed corpus and its regressions/<name> inputs once (-runs=0: each input, no mutation), so
# `ctest` in the fuzz build is a quick smoke test.
function(georeg_add_fuzzer name source seeds)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE georeg_io_fuzz)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${_fuzz_flags})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${GEOREG_FUZZ_SANITIZERS})
  add_dependencies(${name} fuzz_seed_corpus)
  if(IS_ABSOLUTE "${seeds}")
    set(_seed_dir "${seeds}")
  else()
    set(_seed_dir "${GEOREG_FUZZ_SEEDS}/${seeds}")
  endif()
  add_test(NAME ${name}_seeds COMMAND ${name} -runs=0 -rss_limit_mb=2048 -malloc_limit_mb=512 ${_seed_dir})
  # Inputs that once crashed this target (kept as found; each also has a GoogleTest in tests/io).
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    add_test(NAME ${name}_regressions COMMAND ${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
endfunction()

georeg_add_fuzzer(fuzz_point_cloud_readers fuzz_point_cloud_readers.cpp all)
georeg_add_fuzzer(fuzz_pcd fuzz_pcd.cpp pcd)
georeg_add_fuzzer(fuzz_ply fuzz_ply.cpp ply)
georeg_add_fuzzer(fuzz_nmea fuzz_nmea.cpp ${CMAKE_CURRENT_SOURCE_DIR}/corpus_nmea)
georeg_add_fuzzer(fuzz_las fuzz_las.cpp ${CMAKE_CURRENT_SOURCE_DIR}/corpus_las)
