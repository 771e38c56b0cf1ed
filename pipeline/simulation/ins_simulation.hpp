#pragma once
// A simulated drive (pipeline/simulation/simulate.hpp) as the INS filter's inputs, and filter options that
// state the simulated sensors' own noise: what the consistency tests, the georeferencing tests and
// the bench feed the filter. A filter told the truth about its noise must then be honest (NEES).

#include "trajectory/ins/ins_filter.hpp"
#include "pipeline/simulation/simulate.hpp"

namespace georeg::simulation {

/// IMU, odometer and GNSS streams of `drive`, GNSS with its white-noise sigmas.
trajectory::InsInputs ins_inputs(const SimulatedDrive& drive);

/// Noise densities, bias walks and initial bias sigmas of the simulated IMU grade, the simulated
/// odometer noise; calibration states left to estimate from generic priors: lever arm 0 +- 2 m,
/// latency 0 +- 0.05 s, odometer scale 0 +- 1 %, mounting 0 +- 0.02 rad, heading 0.05 rad.
trajectory::InsOptions ins_options_for(const SimulatedDrive& drive);

}  // namespace georeg::simulation
