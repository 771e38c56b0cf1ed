// `georeg las info FILE [--json]`: a LAS file's header next to a pass over its points (pipeline/las_info.hpp).

#include "apps/commands.hpp"

#include "pipeline/las_info.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace georeg::apps {

namespace {

struct LasInfoArgs {
  std::string file;
  bool json = false;
};

}  // namespace

void add_las_command(CLI::App& app, Command& run) {
  CLI::App* las = app.add_subcommand("las", "Inspect LAS files");
  las->require_subcommand(1);
  auto args = std::make_shared<LasInfoArgs>();
  CLI::App* info = las->add_subcommand("info", "Print a LAS file's header, VLRs, counts by return and class, bounds");
  info->add_option("file", args->file, "LAS file (1.0–1.4)")->required();
  info->add_flag("--json", args->json, "Print JSON instead of text");
  info->footer("Example:\n  georeg las info survey.las --json");
  info->callback([&run, args]() {
    run = [args]() {
      const pipeline::LasInfo report = pipeline::read_las_info(args->file);
      if (args->json) {
        std::cout << pipeline::las_info_json(report).dump(2) << "\n";
      } else {
        std::cout << pipeline::las_info_text(report);
      }
      return 0;
    };
  });
}

}  // namespace georeg::apps
