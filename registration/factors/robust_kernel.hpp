#pragma once
// Robust kernels for iteratively reweighted least squares (Zhang 1997, "Parameter estimation
// techniques", table 1). `r` is the (Mahalanobis) residual norm, `k` the kernel scale in the same
// unit. weight() is rho'(r)/r, the IRLS weight; rho() is the cost used to accept LM steps.

#include <cmath>
#include <stdexcept>
#include <string>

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

inline RobustKernel parse_kernel(const std::string& name) {
  if (name == "none") return RobustKernel::None;
  if (name == "huber") return RobustKernel::Huber;
  if (name == "cauchy") return RobustKernel::Cauchy;
  if (name == "geman-mcclure" || name == "gm") return RobustKernel::GemanMcClure;
  throw std::invalid_argument("unknown robust kernel '" + name +
                              "' (expected none, huber, cauchy or geman-mcclure)");
}

inline const char* kernel_name(RobustKernel k) {
  switch (k) {
    case RobustKernel::None: return "none";
    case RobustKernel::Huber: return "huber";
    case RobustKernel::Cauchy: return "cauchy";
    case RobustKernel::GemanMcClure: return "geman-mcclure";
  }
  return "none";
}

}  // namespace georeg::registration
