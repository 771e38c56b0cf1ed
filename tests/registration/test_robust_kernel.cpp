// Robust kernels of the factors (registration/factors/robust_kernel.hpp): the IRLS weight is
// rho'(r) / r for every kernel, and an unknown kernel name is refused.

#include "registration/factors/robust_kernel.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace georeg;
using namespace georeg::registration;

TEST(RobustKernel, WeightIsDerivativeOfRhoOverResidual) {
  for (RobustKernel type : {RobustKernel::None, RobustKernel::Huber, RobustKernel::Cauchy, RobustKernel::GemanMcClure}) {
    const KernelSpec k{type, 0.7};
    for (double r : {0.1, 0.5, 1.0, 3.0}) {
      const double h = 1e-6;
      const double drho = (kernel_rho(k, (r + h) * (r + h)) - kernel_rho(k, (r - h) * (r - h))) / (2 * h);
      EXPECT_NEAR(kernel_weight(k, r * r), drho / r, 1e-6) << to_string(type) << " r=" << r;
    }
  }
  EXPECT_THROW(parse_kernel("tukey"), std::invalid_argument);
}
