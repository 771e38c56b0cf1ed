#pragma once
// `make demo` / `georeg demo`: runs what georeg can do today on real data with a reference and
// writes a report (report.json and report.md): pairwise fine registration of the HDL-32E pair
// with every method, accuracy against the published reference, a posteriori standard deviations,
// robustness from seeded random starts, coarse-to-fine from arbitrary starts, and the INS filter
// on the comma2k19 drive against its reference. Grows with the pipeline.

#include <functional>
#include <string>

namespace georeg::pipeline {

struct DemoOptions {
  std::string data_dir;    ///< the shared data folder ($GEOREG_DATA)
  std::string out_dir;     ///< created if missing; report.json and report.md are written there
  int random_starts = 20;  ///< seeded starts for the robustness figure
  int coarse_starts = 5;   ///< seeded arbitrary starts for the coarse-to-fine figure
  int threads = 1;
};

/// Runs the demo; `progress` receives one line per step. Throws io::InputError on missing data.
/// Returns the path of report.md.
std::string run_demo(const DemoOptions& options, const std::function<void(const std::string&)>& progress);

}  // namespace georeg::pipeline
