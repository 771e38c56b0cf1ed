#pragma once
// The verdict on a registration, separate from `converged`: a converged optimiser may sit in a
// wrong basin, on too little overlap, or on options that do not fit the data's scale. Each test
// compares a figure of the result with a bound relative to the data (the gate, the voxel, the
// cloud's extent), so the same bounds serve a 0.2 m object and a street:
//   - overlap: fitness and inlier count (a 6-parameter pose from a few points has no redundancy);
//   - spread: for aligned surfaces the point-to-plane residuals stay near the noise, while for
//     unrelated surfaces a point's nearest neighbour within the gate g lies at a distance spread
//     over [0, g] in a random direction, which gives an RMS point-to-plane residual of about
//     g / 3 (E[d^2] = g^2 / 3, E[cos^2] = 1 / 3). Aligned, two scans of a surface of roughness
//     sigma differ by about sqrt(2) sigma normal to it: with a gate tight against the noise that
//     bound (with a margin of 1.5), not the gate's, is the one to exceed — and below about 8
//     sigmas of gate the spread cannot tell a wrong pose from a right one at all. The distances themselves are no test: on a
//     LiDAR's sparse rings they fill a tight gate even when the pose is right;
//   - geometry: a degenerate constraint matrix (stability.hpp);
//   - progress: a result that fits worse than its start moved away from the answer;
//   - scale: a gate below the voxel, NDT cells too large for the cloud or too small for the voxel.
// docs/registration.md gives the figures of right and wrong alignments on the real pairs that
// chose the default bounds; the registration tests record the verdict of every run they make.

#include <cstddef>
#include <string>
#include <vector>

namespace georeg::registration {

struct ValidityOptions {
  double min_fitness = 0.05;        ///< inlier fraction of the source below this: too little overlap
  std::size_t min_inliers = 30;     ///< fewer inliers cannot fix 6 parameters with redundancy
  double max_plane_spread = 0.25;   ///< RMS point-to-plane residual / gate above this: not aligned (unrelated: ~1/3)
  double max_ndt_cell_fraction = 0.25;  ///< NDT cell / target extent above this: too few cells to shape it
  double min_ndt_cell_voxels = 2.0;     ///< NDT cell / voxel below this: too few points per cell
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// The figures a verdict is drawn from (all in metres, measured at the finest level).
struct ValidityEvidence {
  bool no_overlap = false;          ///< the optimiser found (almost) no correspondences
  bool degenerate = false;
  double degeneracy_ratio = 0.0;
  double fitness = 0.0;
  std::size_t num_inliers = 0;
  double plane_rmse = 0.0;
  double surface_noise = 0.0;       ///< the target's roughness (stability.hpp surface_roughness)
  double start_fitness = 0.0;       ///< fitness of the initial pose on a sample of the source, same gate
  double end_fitness = 0.0;         ///< the same sample at the result (a loss beyond 10 % of the start's fails)
  double gate = 0.0;                ///< final correspondence gate
  double voxel = 0.0;               ///< 0: not downsampled
  double ndt_cell = 0.0;            ///< 0: not NDT
  double target_extent = 0.0;       ///< RMS distance of the target's points from their centroid
};

/// One reason per failed test, each naming the figure, its bound and what it means; empty: valid.
std::vector<std::string> validity_reasons(const ValidityEvidence& evidence, const ValidityOptions& options);

}  // namespace georeg::registration
