#pragma once
// Assertions on the errors georeg raises: an io::InputError naming file and record, and the message
// of a std::invalid_argument (options and arguments).

#include "io/error.hpp"

#include <gtest/gtest.h>

#include <initializer_list>
#include <stdexcept>
#include <string>

namespace georeg::test {

/// Runs f, expecting an io::InputError whose message contains every phrase (file name first).
template <typename F>
void expect_input_error(F&& f, std::initializer_list<std::string> phrases) {
  try {
    f();
    ADD_FAILURE() << "expected io::InputError, nothing was thrown";
  } catch (const io::InputError& e) {
    const std::string msg = e.what();
    for (const std::string& p : phrases) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

/// Runs f and returns the std::invalid_argument message ("" and a failure if none is thrown).
template <class F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument";
  return {};
}

}  // namespace georeg::test
