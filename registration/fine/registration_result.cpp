#include "registration/fine/registration_result.hpp"

#include <cmath>
#include <cstdio>

namespace georeg::registration {

const char* termination_name(Termination t) {
  switch (t) {
    case Termination::Converged: return "converged";
    case Termination::MaxIterations: return "max_iterations";
    case Termination::TooFewCorrespondences: return "too_few_correspondences";
    case Termination::InsufficientPoints: return "insufficient_points";
    case Termination::Degenerate: return "degenerate";
  }
  return "unknown";
}

std::string RegistrationResult::brief_report() const {
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "%s after %d iterations: fitness %.3f, inlier RMSE %.4f m, %zu inliers, "
                "degeneracy ratio %.2e",
                termination_name(termination), iterations, fitness, inlier_rmse, num_inliers,
                degeneracy_ratio);
  return buf;
}

}  // namespace georeg::registration
