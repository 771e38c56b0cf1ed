#pragma once
// Robust kernels for iteratively reweighted least squares (Zhang 1997, "Parameter estimation
// techniques", table 1). Both functions take r_sq, the square of the (Mahalanobis) residual norm r;
// the kernel scale k is in the unit of r. kernel_weight() is rho'(r)/r, the IRLS weight;
// kernel_rho() is rho(r), the cost used to accept Levenberg-Marquardt steps.

#include <cmath>
#include <string_view>

namespace georeg::registration {

enum class RobustKernel { None, Huber, Cauchy, GemanMcClure };

struct KernelSpec {
  RobustKernel type = RobustKernel::None;
  double scale = 1.0;  ///< k, in the residual's unit (metres for point-to-point / plane)
};

inline double kernel_weight(const KernelSpec& kernel, double r_sq) {
  const double k = kernel.scale;
  switch (kernel.type) {
    case RobustKernel::None:
      return 1.0;
    case RobustKernel::Huber: {
      const double r = std::sqrt(r_sq);
      return r <= k ? 1.0 : k / r;
    }
    case RobustKernel::Cauchy:
      return 1.0 / (1.0 + r_sq / (k * k));
    case RobustKernel::GemanMcClure: {
      const double d = k * k / (k * k + r_sq);
      return d * d;
    }
  }
  return 1.0;
}

inline double kernel_rho(const KernelSpec& kernel, double r_sq) {
  const double k = kernel.scale;
  switch (kernel.type) {
    case RobustKernel::None:
      return 0.5 * r_sq;
    case RobustKernel::Huber: {
      const double r = std::sqrt(r_sq);
      return r <= k ? 0.5 * r_sq : k * (r - 0.5 * k);
    }
    case RobustKernel::Cauchy:
      return 0.5 * k * k * std::log1p(r_sq / (k * k));
    case RobustKernel::GemanMcClure:
      return 0.5 * r_sq * k * k / (k * k + r_sq);
  }
  return 0.5 * r_sq;
}

const char* to_string(RobustKernel k);  ///< "none", "huber", "cauchy", "geman-mcclure"
/// Also takes "gm" for Geman-McClure; throws std::invalid_argument naming the choices.
RobustKernel parse_kernel(std::string_view name);

}  // namespace georeg::registration
