# CLI tests run the built binary (see cli_tests.sh).
