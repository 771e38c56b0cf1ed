// `georeg trajectory evaluate`: ATE / RPE of an estimated trajectory against a reference
// (pipeline/navigation/trajectory_evaluation.hpp), written as metrics.json with the settings used, plus a
// short summary.

#include "apps/commands.hpp"

#include "pipeline/navigation/trajectory_evaluation.hpp"

#include <cstdio>
#include <memory>

namespace georeg::apps {

namespace {

int evaluate(const pipeline::TrajectoryEvaluationJob& job) {
  const trajectory::MetricsResult r = pipeline::evaluate_trajectories(job);
  std::printf("georeg trajectory evaluate: %s vs %s -> %s\n  %s\n", job.estimate.c_str(), job.reference.c_str(),
              job.out.c_str(), r.brief_report().c_str());
  return 0;
}

}  // namespace

void add_trajectory_evaluate_command(CLI::App& trajectory_subcommand, Command& run) {
  auto a = std::make_shared<pipeline::TrajectoryEvaluationJob>();
  CLI::App* cmd = trajectory_subcommand.add_subcommand(
      "evaluate", "ATE / RPE of an estimated trajectory against a reference (like evo_ape / evo_rpe)");
  const char* formats = "tum | kitti | csv | comma2k19 | comma2k19-gnss (default: by extension .tum/.txt, .kitti, .csv)";
  cmd->add_option("--est", a->estimate, "Estimated trajectory")->required();
  cmd->add_option("--ref", a->reference, "Reference trajectory")->required();
  cmd->add_option("--out", a->out, "metrics.json to write")->required();
  cmd->add_option("--est-format", a->estimate_format, formats);
  cmd->add_option("--ref-format", a->reference_format, formats);
  cmd->add_option("--est-times", a->estimate_times, "KITTI: times file of --est (default: <est>.times)");
  cmd->add_option("--ref-times", a->reference_times, "KITTI: times file of --ref (default: <ref>.times)");
  cmd->add_option("--kitti-rate", a->kitti_rate_hz, "KITTI: times from this rate [Hz] from 0 s instead of a file");
  cmd->add_option("--window", a->window, "Evaluate only t0:t1 [s] on the reference's time axis (either side may be empty)");
  cmd->add_option("--align", a->alignment, "none | se3 | sim3 | origin (Umeyama 1991 for se3 / sim3)")->capture_default_str();
  cmd->add_option("--rpe-delta", a->rpe_delta, "RPE over a delta: 10m (reference path) | 1s | none")->capture_default_str();
  cmd->add_option("--time-offset", a->time_offset_s, "Added to estimate times [s] before association")->capture_default_str();
  cmd->add_option("--ref-lever", a->ref_lever_m,
                  "x,y,z [m]: the reference's body origin in the estimate's body frame, from a calibration")
      ->expected(3)->delimiter(',');
  cmd->add_option("--ref-boresight", a->ref_boresight_deg,
                  "roll,pitch,yaw [deg]: the reference's body axes in the estimate's (z-y-x), from a calibration")
      ->expected(3)->delimiter(',');
  cmd->add_option("--max-gap", a->max_gap_s, "Longest reference step interpolated across [s]")->capture_default_str();
  cmd->footer("Example:\n  georeg trajectory evaluate --est traj.csv --ref reference.csv --ref-format comma2k19 --align se3 --out metrics.json");
  cmd->callback([&run, a]() { run = [a]() { return evaluate(*a); }; });
}

}  // namespace georeg::apps
