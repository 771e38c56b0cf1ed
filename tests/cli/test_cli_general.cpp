// The georeg command line as a whole: --help (and a subcommand's --help) and --version.

#include "cli_fixture.hpp"

#include <gtest/gtest.h>

#include <string>

TEST_F(Cli, HelpAndVersionSucceedAndPrintUsageAndProgramName) {
  CliRun r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("register"), std::string::npos);
  r = run("register --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--max-corr"), std::string::npos);
  r = run("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("georeg"), std::string::npos);
}
