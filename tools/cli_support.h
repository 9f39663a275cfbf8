// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Helpers shared by the subcommands of the `ikopt` program: the error type, the model options
// every command takes (--model, --floating-base), number formatting and a plain-text table.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/collision_loader.h"
#include "skeleton/skeleton.h"

namespace ikopt::cli {

/// Exit codes of the program (also listed in `ikopt --help`).
inline constexpr int kExitFailure = 1;       ///< bad input (file, model, goal file) or failure
inline constexpr int kExitUsage = 2;         ///< bad command line (unknown option, missing value)
inline constexpr int kExitNotConverged = 3;  ///< `solve` ran but did not converge

/// Thrown by a command's callback: main prints "ikopt: <message>" as one line on stderr and
/// exits with exit_code(). The message names the option or file at fault.
class CommandError : public std::runtime_error {
 public:
  explicit CommandError(const std::string& message, int exit_code = kExitFailure)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

/// Parses argv and runs the selected subcommand's callback. --help prints to stdout and
/// returns 0; every error becomes one line "ikopt: ..." on stderr and a non-zero code.
/// Never throws.
int RunApp(CLI::App& app, int argc, char** argv);

/// The model options shared by the commands.
struct ModelOptions {
  std::string path;            ///< URDF file; empty: the embedded default model
  bool floating_base = false;  ///< add a floating joint above the URDF root
};

/// Adds --model FILE and --floating-base to a subcommand, writing into *options (which must
/// outlive the app).
void AddModelOptions(CLI::App& command, ModelOptions* options);

/// Adds --priorities MODE (the names of solver/solver_options.h's Priorities) with `help`,
/// writing into *mode (empty when not given; ParsePriorities reads it).
void AddPrioritiesOption(CLI::App& command, std::string* mode, const std::string& help);

/// Loads the model chosen by the options. Throws CommandError("--model FILE: <loader error>").
std::shared_ptr<const Skeleton> LoadModel(const ModelOptions& options);

/// "panda (embedded, data/default_model/panda.urdf)" or the file path, plus " + floating base".
std::string ModelLabel(const ModelOptions& options);

/// The collision options of `check` and `solve` (io/collision_loader.h).
struct CollisionCliOptions {
  std::vector<std::string> package_paths;  ///< --package-path DIR (repeatable)
  std::string srdf_path;                   ///< --srdf FILE
  bool ignore_missing_meshes = false;      ///< --ignore-missing-meshes
  int samples = 0;                         ///< --pair-samples N (never/always rule; 0: off)
  bool keep_default_pairs = false;         ///< --keep-default-pairs (default-pose rule off)
};

/// Adds --package-path, --srdf, --ignore-missing-meshes, --pair-samples and
/// --keep-default-pairs to a subcommand.
void AddCollisionOptions(CLI::App& command, CollisionCliOptions* options);

/// The collision geometry of the chosen model (the embedded model: its own URDF text).
/// Throws CommandError("--model FILE: <loader error>").
CollisionSetup LoadCollision(const ModelOptions& model, const Skeleton& skeleton,
                             const CollisionCliOptions& options);

/// x with `precision` significant digits ("%.*g"), "inf" / "-inf" for infinities.
std::string FormatNumber(double x, int precision = 6);
/// x with a fixed number of decimals, "inf" / "-inf" for infinities.
std::string FormatFixed(double x, int decimals);

/// Throws CommandError("--solver NAME: unknown solver (known: ...)") unless `name` is empty or a
/// solver MakeSolver knows.
void CheckSolverOption(const std::string& name);

/// One output file of a command: written only when path is non-empty.
struct OutputFile {
  std::string option, path, text;
};
/// Writes each output atomically (io/atomic_file.h), printing "wrote <path>"; a failure throws
/// CommandError("<option> <path>: <reason>").
void WriteOutputs(const std::vector<OutputFile>& outputs);

/// Prints the first 10 frames whose status is not "converged", with their reason. Frames: a range
/// of structs with frame, status and reason (AnimationFrameStats, RetargetFrameStats).
template <typename Frames>
void PrintNotConverged(const Frames& frames, std::ostream& out) {
  int shown = 0;
  for (const auto& f : frames) {
    if (f.status == "converged") continue;
    if (shown == 0) out << "\nframes not converged (first 10):\n";
    if (shown++ < 10) out << "  frame " << f.frame << ": " << f.status << ": " << f.reason << '\n';
  }
}

/// Throws CommandError("<failed> of <n> frames failed numerically ...", kExitNotConverged) when
/// failed > 0 (the outputs are written before).
void ThrowIfFramesFailed(int failed, int n);

/// A frame number given on the command line: `item`, a part of `option`'s value `text`.
/// Throws CommandError("<option> <text>: '<item>' is not a frame number<hint>").
int ParseFrameNumber(const std::string& item, const std::string& option, const std::string& text,
                     const std::string& hint = "");
/// A comma-separated list of frame numbers (ParseFrameNumber on each item); empty for "".
std::vector<int> ParseFrameList(const std::string& text, const std::string& option,
                                const std::string& hint = "");

/// The p-th percentile (0 < p ≤ 100, nearest rank) of v; 0 for an empty v.
double Percentile(std::vector<double> v, double p);

/// Replaces line breaks by "; " so that an error message stays on one line.
std::string OneLine(const std::string& text);

/// A plain-text table: left-aligned columns separated by two spaces; the header row is
/// underlined with dashes.
class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header) : header_(std::move(header)) {}
  void AddRow(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void Print(std::ostream& out, const std::string& indent = "") const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace ikopt::cli
