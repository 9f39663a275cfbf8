// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "tools/cli_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>

#include "io/atomic_file.h"
#include "io/default_model.h"
#include "io/urdf_loader.h"
#include "solver/solver.h"
#include "solver/solver_names.h"
#include "solver/solver_options.h"

namespace ikopt::cli {

void CheckSolverOption(const std::string& name) {
  if (name.empty() || MakeSolver(name)) return;
  std::string known;
  for (const std::string& n : SolverNames()) known += (known.empty() ? "" : ", ") + n;
  throw CommandError("--solver " + name + ": unknown solver (known: " + known + ")");
}

void WriteOutputs(const std::vector<OutputFile>& outputs) {
  for (const OutputFile& o : outputs) {
    if (o.path.empty()) continue;
    Expected<bool> w = WriteFileAtomically(o.path, o.text);
    if (!w.ok()) throw CommandError(o.option + " " + w.error());
    std::cout << "wrote " << o.path << '\n';
  }
}

void ThrowIfFramesFailed(int failed, int n) {
  if (failed == 0) return;
  throw CommandError(std::to_string(failed) + " of " + std::to_string(n) +
                         " frames failed numerically (they keep their warm start); outputs "
                         "written",
                     kExitNotConverged);
}

int ParseFrameNumber(const std::string& item, const std::string& option, const std::string& text,
                     const std::string& hint) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(item, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != item.size()) {
    throw CommandError(option + " " + text + ": '" + item + "' is not a frame number" + hint);
  }
  return v;
}

std::vector<int> ParseFrameList(const std::string& text, const std::string& option,
                                const std::string& hint) {
  std::vector<int> frames;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) frames.push_back(ParseFrameNumber(item, option, text, hint));
  return frames;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(v.size()));
  const std::size_t k = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  return v[std::min(v.size() - 1, k)];
}

std::string OneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\r') continue;
    if (c == '\n') {
      // Trailing line breaks vanish; inner ones become "; ".
      if (i + 1 < text.size()) out += "; ";
      continue;
    }
    out += c;
  }
  return out;
}

namespace {

int PrintError(const std::string& message, int code) {
  std::cerr << "ikopt: " << OneLine(message) << '\n';
  return code;
}

}  // namespace

int RunApp(CLI::App& app, int argc, char** argv) {
  try {
    if (argc > 1 && argv[1][0] != '-') {
      // CLI11 would say "A subcommand is required" for a misspelt command: name it instead.
      std::string names;
      bool known = false;
      for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        names += (names.empty() ? "" : ", ") + sub->get_name();
        known = known || sub->get_name() == argv[1];
      }
      if (!known) {
        return PrintError(std::string("unknown command '") + argv[1] + "' (commands: " + names +
                              "; see 'ikopt --help')",
                          kExitUsage);
      }
    }
    app.parse(argc, argv);
    return 0;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // prints the help of the selected subcommand to stdout, returns 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Point at the help of the subcommand being parsed, if any.
    std::string help = "ikopt --help";
    const std::vector<CLI::App*> selected = app.get_subcommands();
    if (!selected.empty()) help = "ikopt " + selected.front()->get_name() + " --help";
    return PrintError(std::string(e.what()) + " (see '" + help + "')", kExitUsage);
  } catch (const CommandError& e) {
    return PrintError(e.what(), e.exit_code());
  } catch (const std::exception& e) {
    return PrintError(std::string("internal error: ") + e.what(), kExitFailure);
  } catch (...) {
    return PrintError("internal error (unknown exception)", kExitFailure);
  }
}

void AddPrioritiesOption(CLI::App& command, std::string* mode, const std::string& help) {
  command.add_option("--priorities", *mode, help)
      ->check(CLI::IsMember({std::string(PrioritiesName(Priorities::kLexicographic)),
                             std::string(PrioritiesName(Priorities::kWeighted))}))
      ->type_name("MODE");
}

void AddModelOptions(CLI::App& command, ModelOptions* options) {
  command
      .add_option("--model", options->path,
                  "URDF file of the model (default: the embedded Franka Panda)")
      ->type_name("FILE");
  command.add_flag("--floating-base", options->floating_base,
                   "add a floating joint (x, y, z, rz, ry, rx; unbounded) above the URDF root, "
                   "as a humanoid needs");
}

std::shared_ptr<const Skeleton> LoadModel(const ModelOptions& options) {
  UrdfOptions urdf;
  urdf.floating_base = options.floating_base;
  if (options.path.empty()) return std::make_shared<const Skeleton>(LoadDefaultModel(urdf));
  Expected<Skeleton> sk = LoadUrdfFile(options.path, urdf);
  if (!sk.ok()) {
    // The loader's messages start with the path ("foo.urdf: cannot open file").
    throw CommandError("--model " + sk.error());
  }
  return std::make_shared<const Skeleton>(std::move(sk).value());
}

void AddCollisionOptions(CLI::App& command, CollisionCliOptions* options) {
  command
      .add_option("--package-path", options->package_paths,
                  "folder that package://NAME/... mesh names resolve in (repeatable; tried as "
                  "DIR/NAME/... then DIR/...; IKOPT_PACKAGE_PATH adds more, colon-separated)")
      ->type_name("DIR")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command
      .add_option("--srdf", options->srdf_path,
                  "SRDF whose <disable_collisions> pairs are not checked")
      ->type_name("FILE");
  command.add_flag("--ignore-missing-meshes", options->ignore_missing_meshes,
                   "warn about a mesh that resolves nowhere and leave it out (default: error)");
  command
      .add_option(
          "--pair-samples", options->samples,
          "random configurations for the never/always-in-collision pair rule (default 0: off; "
          "a pair disabled as never is not checked by collision goals)")
      ->type_name("N")
      ->check(CLI::NonNegativeNumber);
  command.add_flag("--keep-default-pairs", options->keep_default_pairs,
                   "also check the link pairs that are in collision at the default pose (0, or "
                   "mid-limits where 0 is outside the limits); default: disabled as 'default'");
}

CollisionSetup LoadCollision(const ModelOptions& model, const Skeleton& skeleton,
                             const CollisionCliOptions& options) {
  CollisionLoadOptions load;
  load.package_paths = options.package_paths;
  load.srdf_path = options.srdf_path;
  load.ignore_missing_meshes = options.ignore_missing_meshes;
  load.pairs.samples = options.samples;
  load.pairs.default_pose = !options.keep_default_pairs;
  Expected<CollisionSetup> setup =
      model.path.empty()
          ? LoadUrdfCollisionString(DefaultModelUrdf(), DefaultModelName(), ".", skeleton, load)
          : LoadUrdfCollision(model.path, skeleton, load);
  if (!setup.ok()) {
    const bool srdf = !options.srdf_path.empty() && setup.error().rfind(options.srdf_path, 0) == 0;
    throw CommandError((srdf ? "--srdf " : "--model ") + OneLine(setup.error()));
  }
  for (const std::string& w : setup->warnings) std::cerr << "ikopt: warning: " << w << '\n';
  return std::move(setup).value();
}

std::string ModelLabel(const ModelOptions& options) {
  std::string label = options.path.empty() ? std::string(DefaultModelName()) : options.path;
  if (options.floating_base) label += " + floating base";
  return label;
}

std::string FormatNumber(double x, int precision) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (std::isnan(x)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", precision, x);
  return buf;
}

std::string FormatFixed(double x, int decimals) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (std::isnan(x)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, x);
  std::string out = buf;
  // A tiny negative value prints as "-0.000": drop the sign, it carries no information.
  if (out[0] == '-' && out.find_first_not_of("-0.") == std::string::npos) out.erase(0, 1);
  return out;
}

void TextTable::Print(std::ostream& out, const std::string& indent) const {
  std::vector<size_t> width(header_.size(), 0);
  auto measure = [&](const std::vector<std::string>& row) {
    for (size_t c = 0; c < row.size() && c < width.size(); ++c) {
      width[c] = std::max(width[c], row[c].size());
    }
  };
  measure(header_);
  for (const auto& row : rows_) measure(row);
  auto print = [&](const std::vector<std::string>& row) {
    std::string line = indent;
    for (size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < row.size() ? row[c] : "";
      line += cell;
      if (c + 1 < width.size()) line += std::string(width[c] - cell.size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << '\n';
  };
  print(header_);
  std::vector<std::string> rule;
  for (size_t w : width) rule.push_back(std::string(w, '-'));
  print(rule);
  for (const auto& row : rows_) print(row);
}

}  // namespace ikopt::cli
