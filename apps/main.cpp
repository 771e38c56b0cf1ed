// georeg: the command-line interface. Each subcommand reads files and writes files; errors become
// one `error:` line on stderr and a non-zero exit code.

#include "apps/commands.hpp"
#include "io/error.hpp"

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"georeg: trajectory, georeferencing, registration and validation of terrestrial laser scans"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "georeg 0.1.0");
  georeg::apps::Command run;
  georeg::apps::add_register_command(app, run);
  georeg::apps::add_demo_command(app, run);
  georeg::apps::add_las_command(app, run);
  georeg::apps::add_georef_command(app, run); georeg::apps::add_convert_command(app, run);
  georeg::apps::add_sensors_command(app, run);
  georeg::apps::add_trajectory_command(app, run);
  georeg::apps::add_odometry_command(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    return run();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
