#include "apps/commands.hpp"

#include "pipeline/demo.hpp"

#include <cstdlib>
#include <iostream>
#include <memory>

namespace georeg::apps {

void add_demo_command(CLI::App& app, Command& run) {
  auto opt = std::make_shared<pipeline::DemoOptions>();
  const char* env = std::getenv("GEOREG_DATA");
  // Never the current directory by accident: $GEOREG_DATA, else the data folder beside the sources.
  opt->data_dir = env && *env ? env : GEOREG_DEFAULT_DATA_DIR;
  opt->out_dir = "out/demo";
  CLI::App* cmd = app.add_subcommand("demo", "Run georeg on real data with a reference and write a report");
  cmd->add_option("--data", opt->data_dir, "Shared data folder (default $GEOREG_DATA, else the shared/data folder beside the sources)")
      ->capture_default_str();
  cmd->footer("Example:\n  georeg demo --out out/demo --starts 20   # then open out/demo/report.md");
  cmd->add_option("--out", opt->out_dir, "Report folder")->capture_default_str();
  cmd->add_option("--starts", opt->random_starts, "Seeded random starts for the robustness figure")->capture_default_str();
  cmd->add_option("--threads", opt->threads, "Worker threads")->capture_default_str();
  cmd->callback([&run, opt]() {
    run = [opt]() {
      const std::string report = pipeline::run_demo(*opt, [](const std::string& line) { std::cout << "  " << line << "\n"; });
      std::cout << "georeg demo: wrote " << report << "\n";
      return 0;
    };
  });
}

}  // namespace georeg::apps
