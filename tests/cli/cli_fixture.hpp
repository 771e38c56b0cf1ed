#pragma once
// The fixture of the georeg command-line tests (test_cli_*.cpp): runs the built binary (GEOREG_BIN)
// in a fresh work dir, captures exit code, stdout and stderr, and checks a failure: one `error:`
// line on stderr, a non-zero exit code and nothing written.

#include "support/test_config.hpp"
#include "support/scratch_dir.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

struct CliRun {
  int exit_code;
  std::string out, err;
};

class Cli : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.file(name); }

  CliRun run(const std::string& args) const {
    const std::string out = path("stdout.txt"), err = path("stderr.txt");
    const std::string cmd = std::string(GEOREG_BIN) + " " + args + " > " + out + " 2> " + err;
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }

  static std::string slurp(const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  /// Files in the work dir other than the captured stdout/stderr.
  std::vector<std::string> outputs() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_.path())) {
      const std::string n = e.path().filename().string();
      if (n != "stdout.txt" && n != "stderr.txt") names.push_back(n);
    }
    return names;
  }

  void expect_error(const CliRun& r, const std::vector<std::string>& phrases) const {
    EXPECT_NE(r.exit_code, 0);
    ASSERT_EQ(r.err.rfind("error: ", 0), 0u) << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line expected: " << r.err;
    for (const auto& p : phrases) EXPECT_NE(r.err.find(p), std::string::npos) << "missing '" << p << "' in: " << r.err;
    EXPECT_TRUE(outputs().empty()) << "left behind: " << outputs().front();
  }

  georeg::test::ScratchDir dir_;
};
