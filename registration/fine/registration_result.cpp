#include "registration/fine/registration_result.hpp"

#include "core/enum_names.hpp"

#include <cmath>
#include <cstdio>

namespace georeg::registration {

namespace {
constexpr EnumName<Termination> kTerminationNames[] = {
    {Termination::Converged, "converged"},
    {Termination::MaxIterations, "max_iterations"},
    {Termination::TooFewCorrespondences, "too_few_correspondences"},
    {Termination::InsufficientPoints, "insufficient_points"},
    {Termination::Degenerate, "degenerate"},
};
}  // namespace

const char* to_string(Termination t) { return enum_name(kTerminationNames, t); }

std::string RegistrationResult::brief_report() const {
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "%s after %d iterations: fitness %.3f, inlier RMSE %.4f m, %zu inliers, "
                "degeneracy ratio %.2e",
                to_string(termination), iterations, fitness, inlier_rmse, num_inliers,
                degeneracy_ratio);
  return buf;
}

}  // namespace georeg::registration
