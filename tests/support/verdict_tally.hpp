#pragma once
// The confusion table of the registration verdict (registration/fine/validity.hpp) over a test's
// seeded runs: each run is right or wrong by the test's own tolerance against the reference, and
// valid or not by its verdict. Recorded as test properties so every run's verdict is on file.

#include <gtest/gtest.h>

#include <string>

namespace georeg::test {

struct VerdictTally {
  int right_valid = 0, right_invalid = 0, wrong_valid = 0, wrong_invalid = 0;

  void add(bool within_tolerance, bool valid) {
    if (within_tolerance) {
      (valid ? right_valid : right_invalid) += 1;
    } else {
      (valid ? wrong_valid : wrong_invalid) += 1;
    }
  }

  /// "right valid/invalid, wrong valid/invalid" under `prefix`.
  void record(const std::string& prefix) const {
    ::testing::Test::RecordProperty(prefix + "_verdict",
                                    "right " + std::to_string(right_valid) + "/" + std::to_string(right_invalid) +
                                        " valid/invalid, wrong " + std::to_string(wrong_valid) + "/" +
                                        std::to_string(wrong_invalid) + " valid/invalid");
  }

  /// False alarms at most 1 % of the right runs; missed wrong runs at most 5 % of the wrong ones
  /// once there are enough of them to say so (20; fewer are recorded, and the whole table over all
  /// tests is what the bound is about).
  void expect_trustworthy() const {
    EXPECT_LE(100 * right_invalid, right_valid + right_invalid) << "false alarms: " << right_invalid;
    if (wrong_valid + wrong_invalid >= 20) {
      EXPECT_LE(100 * wrong_valid, 5 * (wrong_valid + wrong_invalid)) << "wrong results called valid: " << wrong_valid;
    }
  }
};

}  // namespace georeg::test
