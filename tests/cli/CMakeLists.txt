georeg_add_test(test_cli SOURCES test_cli.cpp LIBS georeg::io nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE GEOREG_BIN="$<TARGET_FILE:georeg>" GEOREG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli georeg)
