// RegistrationOptions (registration/fine/registration.hpp): validate() names the bad field,
// register_clouds refuses invalid options, and an unknown method name is refused.

#include "registration/fine/registration.hpp"
#include "simulated_scene.hpp"
#include "support/expect_error.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

using namespace georeg;
using namespace georeg::registration;

namespace {

using test::simulated_scene;

}  // namespace

TEST(RegistrationOptions, ValidateNamesTheBadField) {
  RegistrationOptions opt;
  EXPECT_NO_THROW(opt.validate());
  opt.max_correspondence_distance = -1;
  EXPECT_NE(georeg::test::invalid_argument_message([&] { opt.validate(); }).find("max_correspondence_distance"), std::string::npos);
  opt = {};
  opt.threads = 0;
  EXPECT_NE(georeg::test::invalid_argument_message([&] { opt.validate(); }).find("threads"), std::string::npos);
  EXPECT_THROW(register_clouds(simulated_scene(10, 1), simulated_scene(10, 1), Eigen::Isometry3d::Identity(), opt),
               std::invalid_argument);
  EXPECT_THROW(parse_method("sicp"), std::invalid_argument);
}
