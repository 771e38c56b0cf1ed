// `georeg trajectory --config traj.yaml --out traj.csv [--smooth] [--set key=value ...]`: the flags
// into a pipeline::TrajectoryJob (pipeline/navigation/trajectory_run.hpp), the filter's progress,
// the summary. `georeg trajectory evaluate` is its subcommand (apps/cmd_trajectory_evaluate.cpp).

#include "apps/commands.hpp"
#include "apps/console.hpp"

#include "pipeline/navigation/trajectory_run.hpp"

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace georeg::apps {

namespace {

struct TrajectoryArgs {
  pipeline::TrajectoryJob job;
  Console console;
};

int run_trajectory(TrajectoryArgs& a) {
  if (a.job.config.empty()) throw CLI::RequiredError("--config (or use `georeg trajectory evaluate`)");
  if (a.job.out.empty()) throw CLI::RequiredError("--out");
  const pipeline::TrajectoryRun run =
      pipeline::run_trajectory(a.job, [&](double f) {
        char line[64];
        std::snprintf(line, sizeof line, "forward filter %3.0f %%", 100.0 * f);
        a.console.progress(line);
      });
  a.console.end_progress();
  a.console.summary(pipeline::summary_text(a.job, run));
  for (const std::string& w : run.config.warnings) {
    if (a.console.quiet()) a.console.warning(w);  // the summary holds them otherwise
  }
  return 0;
}

}  // namespace

void add_trajectory_command(CLI::App& app, Command& run) {
  auto a = std::make_shared<TrajectoryArgs>();
  CLI::App* cmd = app.add_subcommand("trajectory", "Estimate a trajectory from GNSS, IMU and odometer (or evaluate one)");
  cmd->require_subcommand(0, 1);
  cmd->add_option("--config", a->job.config, "YAML naming streams, column maps, lever arms, noise and test levels");
  cmd->add_option("--out", a->job.out, "trajectory CSV to write (time, E/N/U, lat/lon/h, roll/pitch/heading, velocity, sigmas)");
  cmd->add_flag("--smooth", a->job.smooth, "Rauch-Tung-Striebel smoother after the forward filter (post-processing)");
  cmd->add_option("--model", a->job.model, "ins (3-D error-state filter) or planar-straight|planar-circle|planar-kinematic; default: the YAML's model")
      ->check(CLI::IsMember({"ins", "planar-straight", "planar-circle", "planar-kinematic"}));
  cmd->add_option("--set", a->job.overrides, "override a YAML key: --set gnss.sigma_m=[2,2,4] (repeatable)");
  cmd->add_option("--frame", a->job.frame, "output coordinates: local (ENU at the first fix), utm (its standard zone) or "
                                      "EPSG:326zz / 327zz")
      ->default_val("local");
  cmd->add_option("--tests-log", a->job.tests_log, "per-update test log CSV (default: OUT with .tests.csv)");
  a->console.add_flags(*cmd);
  cmd->footer("Example:\n  georeg trajectory --config examples/comma2k19.yaml --out traj.csv --smooth --frame utm");
  add_trajectory_evaluate_command(*cmd, run);
  CLI::App* evaluate = cmd->get_subcommand("evaluate");
  cmd->callback([&run, a, evaluate]() {
    if (evaluate->parsed()) return;
    run = [a]() { return run_trajectory(*a); };
  });
}

}  // namespace georeg::apps
