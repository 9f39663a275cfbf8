// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The subcommands of the `ikopt` program. Each lives in its own file tools/<name>_command.cc
// (globbed by tools/CMakeLists.txt) and registers itself on the app with one function:
//
//   void Add<Name>Command(CLI::App& app);   // adds the subcommand, its options and callback
//
// A command's callback runs inside app.parse() (tools/main.cc). It reports bad input or a
// failure by throwing cli::CommandError (tools/cli_support.h); main prints its message as ONE
// line on stderr ("ikopt: --model foo.urdf: cannot open file") and exits with its code.
// To add a command: write tools/<name>_command.cc defining Add<Name>Command, declare it
// below, and add one line to the list in tools/main.cc.
#pragma once

#include <CLI/CLI.hpp>

namespace ikopt::cli {

/// `ikopt info`: the kinematic tree of a model (tools/info_command.cc).
void AddInfoCommand(CLI::App& app);
/// `ikopt solve`: solves a goal file on a model (tools/solve_command.cc).
void AddSolveCommand(CLI::App& app);

/// `ikopt check`: the collision model of a URDF and, for a pose, the close pairs
/// (tools/check_command.cc, io/collision_loader.h).
void AddCheckCommand(CLI::App& app);

/// `ikopt animate`: edits a BVH clip frame by frame with whole-figure IK
/// (tools/animate_command.cc, character/motion_edit.h).
void AddAnimateCommand(CLI::App& app);

/// `ikopt retarget`: plays a BVH clip on a humanoid robot (tools/retarget_command.cc,
/// character/retarget.h).
void AddRetargetCommand(CLI::App& app);

/// `ikopt bench`: solve rate and time, TRAC-IK protocol, KDL side by side
/// (tools/bench_command.cc, bench/harness.h).
void AddBenchCommand(CLI::App& app);

/// `ikopt view`: a self-contained 3D page of a model, pose, motion or edited clip
/// (tools/view_command.cc, docs/viewer.md).
void AddViewCommand(CLI::App& app);

/// `ikopt serve`: the same page live on a local HTTP server with drag-to-solve
/// (tools/serve_command.cc, docs/viewer.md).
void AddServeCommand(CLI::App& app);

}  // namespace ikopt::cli
