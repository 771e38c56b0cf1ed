#pragma once
// The flags of `georeg register` behind the job's option fields: an options error names the flag
// the user typed ("--max-corr: must be > 0 [m]"), not the field behind it.

#include <stdexcept>
#include <string>
#include <utility>

namespace georeg::apps {

/// An options error in the user's words: "options.voxel_size must be ..." names the flag instead.
[[noreturn]] inline void rethrow_with_flag(const std::invalid_argument& e) {
  static const std::pair<const char*, const char*> kFlags[] = {
      {"options.voxel_size", "--voxel"},
      {"options.max_correspondence_distance", "--max-corr"},
      {"options.initial_gate_factor", "--gate-factor"},
      {"options.num_neighbors", "--neighbors"},
      {"options.ndt_resolution", "--ndt-resolution"},
      {"options.kernel.scale", "--kernel-scale"},
      {"options.max_iterations", "--max-iterations"},
      {"options.pyramid_levels", "--pyramid"},
      {"options.threads", "--threads"},
      {"coarse options.voxel_size", "--coarse-voxel"},
      {"coarse options.solver.noise_bound", "--coarse-noise"},
      {"target options.alpha_w", "--target-alpha"},
  };
  const std::string what = e.what();
  for (const auto& [field, flag] : kFlags) {
    const std::string f = field;
    if (what.rfind(f + " ", 0) == 0) throw std::invalid_argument(std::string(flag) + ": " + what.substr(f.size() + 1));
  }
  throw e;
}

}  // namespace georeg::apps
