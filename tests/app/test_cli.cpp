// The command line as a user meets it: --help on every subcommand, exit codes for bad usage,
// the progress bar on a terminal and plain log lines otherwise.
#include <gtest/gtest.h>

#include <regex>

#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

const fs::path kYard = fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "yard_demo.yaml";

std::vector<std::string> subcommands() {
  const CommandResult help = run_radar4d("--help");
  EXPECT_EQ(help.exit_code, 0);
  std::vector<std::string> names;
  bool in_list = false;
  for (const auto& line : split_lines(help.out)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_list = true;
      continue;
    }
    std::smatch m;
    if (in_list && std::regex_match(line, m, std::regex(R"(  ([a-z][a-z0-9-]*)\s+.*)"))) names.push_back(m[1]);
  }
  return names;
}

TEST(Cli, EverySubcommandHasHelp) {
  const auto names = subcommands();
  ASSERT_FALSE(names.empty());
  EXPECT_NE(std::find(names.begin(), names.end(), "simulate"), names.end());
  for (const auto& name : names) {
    const CommandResult r = run_radar4d(name + " --help");
    EXPECT_EQ(r.exit_code, 0) << name;
    EXPECT_NE(r.out.find("Usage: radar4d " + name), std::string::npos) << name << ":\n" << r.out;
  }
}

TEST(Cli, BadUsageExitsWithTwoAndOneErrorLine) {
  for (const std::string args : {"", "simulate", "simulate a.yaml --frames 0", "simulate a.yaml --threads x",
                                 "simulate a.yaml --no-such-flag", "no-such-command"}) {
    const CommandResult r = run_radar4d(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    const auto lines = split_lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << args << ":\n" << r.err;
    EXPECT_EQ(lines[0].rfind("radar4d: error: ", 0), 0u) << lines[0];
  }
  EXPECT_NE(run_radar4d("no-such-command").err.find("unknown command 'no-such-command'"), std::string::npos);
}

TEST(Cli, ProgressBarOnATerminalAndLogLinesOtherwise) {
  TempDir dir;
  // script(1) runs the command on a pseudo-terminal.
  const CommandResult tty = run_command("script -qec \"" + std::string(RADAR4D_BINARY) + " simulate " + kYard.string() +
                                        " --frames 4 --out " + (dir / "tty").string() + "\" /dev/null");
  ASSERT_EQ(tty.exit_code, 0) << tty.out << tty.err;
  EXPECT_NE(tty.out.find("simulate ["), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find("4/4 frames"), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find('\r'), std::string::npos);

  const CommandResult piped = run_radar4d("simulate " + quote(kYard) + " --frames 4 --out " + quote(dir / "pipe"));
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err.find('\r'), std::string::npos);
  EXPECT_EQ(piped.err.find("simulate ["), std::string::npos);
  // Log lines at each tenth passed after the first report: 2/4 and 3/4 (the last is the summary
  // line instead).
  EXPECT_NE(piped.err.find("simulate: 2/4 frames"), std::string::npos) << piped.err;
  EXPECT_NE(piped.err.find("wrote 4 frames"), std::string::npos) << piped.err;
}

}  // namespace
}  // namespace radar4d::testing
