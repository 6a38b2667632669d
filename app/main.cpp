// radar4d: one executable, subcommands. Exit codes: 0 success, 2 bad usage or bad input
// ("radar4d: error: <file>[:<line>]: <what>"), 1 any other failure.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <map>

#include "app/commands.hpp"
#include "core/error.hpp"

namespace {

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "radar4d: error: %s\n", message.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("radar4d: 4D imaging radar simulation and TMVA4D people segmentation", "radar4d");
  app.require_subcommand(1);
  app.fallthrough();  // global options (--log-level) may follow the subcommand too
  app.set_version_flag("--version", "radar4d 0.1.0");
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "Log level: trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();

  std::map<CLI::App*, radar4d::app::Command> commands;
  auto add = [&](radar4d::app::Command command) { commands[app.get_subcommands({}).back()] = std::move(command); };
#ifndef RADAR4D_INFER_ONLY
  add(radar4d::app::add_run_command(app));
  add(radar4d::app::add_simulate_command(app));
  add(radar4d::app::add_generate_command(app));
  add(radar4d::app::add_project_command(app));
  add(radar4d::app::add_extract_command(app));
  add(radar4d::app::add_render_command(app));
  add(radar4d::app::add_golden_command(app));
  add(radar4d::app::add_stress_command(app));
#endif
  add(radar4d::app::add_models_command(app));
  add(radar4d::app::add_train_command(app));
  add(radar4d::app::add_eval_command(app));
  add(radar4d::app::add_infer_command(app));

  auto is_subcommand = [&](const std::string& name) {
    for (const CLI::App* sub : app.get_subcommands({})) {
      if (sub->get_name() == name) return true;
    }
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !is_subcommand(argv[1])) {
#ifdef RADAR4D_INFER_ONLY
    return fail(2, std::string("unknown command '") + argv[1] +
                       "' (this radar4d is the infer-only build: models, train, eval, infer; see radar4d --help)");
#else
    return fail(2, std::string("unknown command '") + argv[1] + "' (see radar4d --help)");
#endif
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(2, std::string(e.what()) + " (see radar4d --help)");
  }

  auto logger = spdlog::stderr_color_mt("radar4d");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S.%e] %^%l%$ %v");
  spdlog::set_level(spdlog::level::from_str(log_level));

  try {
    for (auto& [subcommand, command] : commands) {
      if (subcommand->parsed()) return command();
    }
    return fail(2, "no subcommand given (see radar4d --help)");
  } catch (const radar4d::InputError& e) {
    return fail(2, e.what());
  } catch (const radar4d::UsageError& e) {
    return fail(2, e.what());
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
}
