#include "registration/fine/validity.hpp"

#include "core/format.hpp"

#include <cmath>
#include <stdexcept>

namespace georeg::registration {

namespace {

/// How far above sqrt(2) sigma an aligned pair's residuals may lie: the two scans' own roughness
/// differs from the target's median, and sampling adds to it (3DMatch: 1.48 sigma).
constexpr double kNoiseMargin = 1.5;

void overlap_reasons(const ValidityEvidence& e, const ValidityOptions& o, std::vector<std::string>& out) {
  if (e.no_overlap) {
    out.push_back("no overlap: fewer than 6 correspondences within the gate at the final pose");
    return;
  }
  if (e.fitness < o.min_fitness) {
    out.push_back(format("too little overlap: fitness %.3f, under %.2f of the source lies within the %.3g m gate",
                         e.fitness, o.min_fitness, e.gate));
  }
  if (e.num_inliers < o.min_inliers) {
    out.push_back(format("too few inliers: %zu within the gate, at least %zu are needed for a 6-parameter pose",
                         e.num_inliers, o.min_inliers));
  }
}

void spread_reasons(const ValidityEvidence& e, const ValidityOptions& o, std::vector<std::string>& out) {
  if (e.num_inliers == 0 || !(e.gate > 0.0)) return;
  const double plane = e.plane_rmse / e.gate;
  const double noise_bound = kNoiseMargin * std::sqrt(2.0) * e.surface_noise;
  if (plane > o.max_plane_spread && e.plane_rmse > noise_bound) {
    out.push_back(format("not aligned: point-to-plane residuals spread over the gate (RMS %.3g m = %.2f of the %.3g m "
                         "gate, above %.2f and above the %.3g m the surfaces' roughness explains; unrelated surfaces "
                         "give about 0.33)",
                         e.plane_rmse, plane, e.gate, o.max_plane_spread, noise_bound));
  }
}

void scale_reasons(const ValidityEvidence& e, const ValidityOptions& o, std::vector<std::string>& out) {
  if (e.voxel > 0.0 && e.gate < e.voxel) {
    out.push_back(format("gate %.3g m below the voxel %.3g m: correspondences between voxel centroids are cut off "
                         "(give a --max-corr of 2-4 voxels)",
                         e.gate, e.voxel));
  }
  if (e.ndt_cell > 0.0 && e.target_extent > 0.0 && e.ndt_cell > o.max_ndt_cell_fraction * e.target_extent) {
    out.push_back(format("NDT cell %.3g m too large for the target (extent %.3g m): a few cells cannot shape its "
                         "distribution (give an --ndt-resolution of 2-4 voxels)",
                         e.ndt_cell, e.target_extent));
  }
  if (e.ndt_cell > 0.0 && e.voxel > 0.0 && e.ndt_cell < o.min_ndt_cell_voxels * e.voxel) {
    out.push_back(format("NDT cell %.3g m under %.1f voxels of %.3g m: too few points per cell", e.ndt_cell,
                         o.min_ndt_cell_voxels, e.voxel));
  }
}

}  // namespace

void ValidityOptions::validate() const {
  if (!(min_fitness >= 0.0 && min_fitness < 1.0)) throw std::invalid_argument("min_fitness must be in [0, 1)");
  if (!(max_plane_spread > 0.0) || !std::isfinite(max_plane_spread)) {
    throw std::invalid_argument("max_plane_spread must be finite and > 0");
  }
  if (!(max_ndt_cell_fraction > 0.0)) throw std::invalid_argument("max_ndt_cell_fraction must be > 0");
  if (!(min_ndt_cell_voxels >= 0.0)) throw std::invalid_argument("min_ndt_cell_voxels must be >= 0");
}

std::vector<std::string> validity_reasons(const ValidityEvidence& e, const ValidityOptions& o) {
  std::vector<std::string> out;
  overlap_reasons(e, o, out);
  if (!e.no_overlap) spread_reasons(e, o, out);
  if (e.degenerate) {
    out.push_back(format("degenerate: the geometry leaves a direction unconstrained (degeneracy ratio %.2g)",
                         e.degeneracy_ratio));
  }
  // A fine stage may trade a little fitness for accuracy (a tight gate, GICP's own cost); a loss
  // beyond a tenth of the start's is a run that went the wrong way.
  if (e.end_fitness < 0.9 * e.start_fitness) {
    out.push_back(format("moved away: fitness %.3f at the result, %.3f at the start", e.end_fitness, e.start_fitness));
  }
  scale_reasons(e, o, out);
  return out;
}

}  // namespace georeg::registration
