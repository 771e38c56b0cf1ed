#pragma once
// Each CLI subcommand registers its options on the app and returns the function that runs it.

#include <CLI/CLI.hpp>

#include <functional>

namespace georeg::apps {

using Command = std::function<int()>;

/// `georeg register`: pairwise fine registration, result.json and optional aligned cloud.
void add_register_command(CLI::App& app, Command& run);

}  // namespace georeg::apps
