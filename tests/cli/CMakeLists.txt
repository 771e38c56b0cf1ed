# One test executable per georeg subcommand; each runs the built binary (GEOREG_BIN), so each
# depends on the georeg target. The Cli fixture is cli_fixture.hpp, GeorefCli georef_fixture.hpp.
foreach(name register georef trajectory sensors las convert odometry general)
  georeg_add_test(test_cli_${name} SOURCES test_cli_${name}.cpp LIBS georeg::io nlohmann_json::nlohmann_json)
  target_compile_definitions(test_cli_${name} PRIVATE GEOREG_BIN="$<TARGET_FILE:georeg>" GEOREG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_cli_${name} georeg)
endforeach()
