// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The `ikopt` program: builds the CLI11 app from the subcommands (tools/commands.h) and turns
// every failure into one line on stderr and a non-zero exit code.
#include <exception>
#include <iostream>

#include "tools/cli_support.h"
#include "tools/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"ikopt: whole-skeleton inverse kinematics as nonlinear programming", "ikopt"};
  app.require_subcommand(1);
  app.footer(
      "Without --model, every command uses the embedded default model (Franka Panda).\n"
      "Exit codes: 0 success, 1 bad input or failure, 2 bad command line, 3 solve did not "
      "converge.");

  // One line per subcommand (tools/<name>_command.cc).
  ikopt::cli::AddInfoCommand(app);
  ikopt::cli::AddBenchCommand(app);
  ikopt::cli::AddAnimateCommand(app);
  ikopt::cli::AddRetargetCommand(app);
  ikopt::cli::AddSolveCommand(app);
  ikopt::cli::AddCheckCommand(app);
  ikopt::cli::AddViewCommand(app);
  ikopt::cli::AddServeCommand(app);

  return ikopt::cli::RunApp(app, argc, argv);
}
