// The subcommands of radar4d. Each registers its options on the CLI11 app and returns the
// function that runs it once parsing succeeded.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace radar4d::app {

using Command = std::function<int()>;

Command add_simulate_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_golden_command(CLI::App& app);
Command add_generate_command(CLI::App& app);
Command add_project_command(CLI::App& app);
Command add_extract_command(CLI::App& app);
Command add_models_command(CLI::App& app);
Command add_train_command(CLI::App& app);
Command add_eval_command(CLI::App& app);
Command add_infer_command(CLI::App& app);
Command add_run_command(CLI::App& app);
Command add_stress_command(CLI::App& app);

}  // namespace radar4d::app
