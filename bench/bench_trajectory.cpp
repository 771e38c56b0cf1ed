// georeg_bench_trajectory: the 3-D INS filter and its smoother on one hour of simulated data
// (200 Hz consumer-grade IMU, 10 Hz odometer, 1 Hz GNSS; pipeline/simulation/simulate.hpp), on one core.
// The target is <= 5 s for the filter and <= 10 s with the smoother. There is no open peer with
// the same inputs to run beside it here (KF-GINS is GNSS/INS only and not packaged in Debian), so
// the figures are absolute, with the sample rate they correspond to.

#include "trajectory/ins/ins_filter.hpp"
#include "pipeline/simulation/ins_simulation.hpp"
#include "trajectory/ins/ins_smoother.hpp"
#include "pipeline/simulation/simulate.hpp"

#include <chrono>
#include <cstdio>

using namespace georeg::trajectory;
using namespace georeg::simulation;

int main() {
  SimulationOptions sim;
  sim.path.shape = PathShape::UrbanGrid;
  sim.path.duration_s = 3600.0;
  sim.imu.grade = ImuGrade::consumer();
  sim.imu.grade.gyro.scale_sigma = sim.imu.grade.accel.scale_sigma = 0.0;
  sim.imu.grade.gyro.misalignment_sigma = sim.imu.grade.accel.misalignment_sigma = 0.0;
  const auto t_sim = std::chrono::steady_clock::now();
  const SimulatedDrive d = simulate_drive(sim);
  const double sim_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_sim).count();

  const InsInputs in = ins_inputs(d);
  InsOptions o;
  o.initial_lever_arm_sigma_m = 2.0;

  const auto t0 = std::chrono::steady_clock::now();
  InsSolution s = run_ins_filter(in, o, TangentFrame(sim.path.origin));
  const auto t1 = std::chrono::steady_clock::now();
  smooth_ins(s, o);
  const auto t2 = std::chrono::steady_clock::now();
  const double filter_s = std::chrono::duration<double>(t1 - t0).count();
  const double smooth_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf("INS, 1 h simulated (%zu IMU, %zu odometer, %zu GNSS samples; simulation %.1f s):\n", in.imu.size(),
              in.odometer.size(), in.gnss.size(), sim_s);
  std::printf("  forward filter   %6.2f s  (%.0f IMU samples/s, %zu epochs, %zu updates)   limit 5 s\n", filter_s,
              in.imu.size() / filter_s, s.epochs.size(), s.updates.size());
  std::printf("  + RTS smoother   %6.2f s  (total %.2f s)                                  limit 10 s\n", smooth_s,
              filter_s + smooth_s);
  return 0;
}
