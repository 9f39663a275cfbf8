// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// `ikopt animate --bvh FILE --goals FILE.json --out FILE.bvh [--limits FILE.json]
//                [--masses FILE.json] [--stats FILE.csv] [--svg FILE] [--frames a,b,c] [--solver
//                NAME]`:
// edits a BVH clip frame by frame with whole-figure IK (character/motion_edit.h; goal-file format
// in docs/character.md).
//
// Nothing is written half-way: every output (BVH, CSV, SVG) is computed in memory first and only
// then written, each to a temporary file renamed into place (io/atomic_file.h); any bad input
// stops the command before a file is touched.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "character/figure.h"
#include "character/motion_edit.h"
#include "io/animation_file.h"
#include "io/animation_stats.h"
#include "io/atomic_file.h"
#include "io/bvh.h"
#include "io/bvh_limits.h"
#include "io/mass_table_file.h"
#include "render/motion_edit_picture.h"
#include "skeleton/kinematics.h"
#include "solver/solver.h"
#include "tools/cli_support.h"
#include "tools/commands.h"

namespace ikopt::cli {
namespace {

struct AnimateCliOptions {
  std::string bvh_path, goals_path, out_path, limits_path, masses_path, stats_path, svg_path,
      frames, solver;
  std::string priorities;  // --priorities: empty = the goal file's solver.priorities
};

std::vector<int> ParseFrames(const std::string& text) {
  std::vector<int> frames = ParseFrameList(text, "--frames", " (expected e.g. 0,120,240)");
  if (frames.empty()) throw CommandError("--frames: empty list");
  return frames;
}

// Largest slide (m) over the contacts of a foot_lock point, on a clip.
double MaxSlide(const Motion& clip, const FigureSkeleton& bvh, FrameId frame,
                const Eigen::Vector3d& p, const std::vector<ContactInterval>& contacts) {
  Kinematics kin(*bvh.skeleton);
  std::vector<Eigen::Vector3d> traj(clip.num_frames());
  for (int t = 0; t < clip.num_frames(); ++t) {
    kin.Update(bvh.FrameConfiguration(clip, t));
    traj[t] = kin.PointPosition(frame, p);
  }
  double slide = 0.0;
  for (const ContactInterval& c : contacts) slide = std::max(slide, ContactSlide(traj, c));
  return slide;
}

void RunAnimate(const AnimateCliOptions& opt) {
  Expected<AnimationSpec> spec = ReadAnimationSpecFile(opt.goals_path);
  if (!spec.ok()) throw CommandError("--goals " + spec.error());
  BvhReadOptions read;
  read.length_scale = spec->bvh_scale;
  Expected<Motion> clip = ReadBvhFile(opt.bvh_path, read);
  if (!clip.ok()) throw CommandError("--bvh " + clip.error());
  if (clip->num_frames() == 0) {
    throw CommandError("--bvh " + opt.bvh_path + ": the clip has no frames (Frames: 0)");
  }
  if (!opt.masses_path.empty()) {
    Expected<std::vector<SegmentMass>> table = ReadSegmentMassTableFile(opt.masses_path);
    if (!table.ok()) throw CommandError("--masses " + table.error());
    spec->mass_table = table.value();
  }
  if (!opt.priorities.empty()) ParsePriorities(opt.priorities, &spec->solver_options.priorities);
  AnimateOptions aopt;
  aopt.solver = opt.solver;
  CheckSolverOption(opt.solver);
  if (!opt.limits_path.empty()) {
    Expected<FigureLimits> lim = ReadBvhLimitsFile(opt.limits_path, clip.value());
    if (!lim.ok()) throw CommandError("--limits " + lim.error());
    aopt.limits = lim.value();
  }
  const int first = spec->first_frame.value_or(0);
  const int last = spec->last_frame.value_or(clip->num_frames() - 1);
  std::vector<int> svg_frames;
  if (!opt.frames.empty()) {
    if (opt.svg_path.empty()) throw CommandError("--frames: only used with --svg");
    svg_frames = ParseFrames(opt.frames);
    for (int t : svg_frames) {
      if (t < first || t > last) {
        throw CommandError("--frames: " + std::to_string(t) + " is outside the edited range [" +
                           std::to_string(first) + ", " + std::to_string(last) + "]");
      }
    }
  }

  Expected<AnimationResult> run = AnimateClip(clip.value(), spec.value(), aopt);
  if (!run.ok()) {
    const std::string& e = run.error();
    if (e.rfind("bvh: ", 0) == 0) throw CommandError("--bvh " + opt.bvh_path + ": " + e.substr(5));
    if (e.rfind("limits: ", 0) == 0) {
      throw CommandError("--limits " + opt.limits_path + ": " + e.substr(8));
    }
    throw CommandError("--goals " + e);
  }
  const AnimationResult& r = run.value();

  // Every output in memory first.
  const std::string bvh_text = WriteBvhString(r.clip);
  const std::string csv_text = opt.stats_path.empty() ? "" : AnimationStatsCsv(r);
  std::string svg_text;
  if (!opt.svg_path.empty()) {
    if (svg_frames.empty()) svg_frames = DefaultAnimationSvgFrames(r);
    svg_text = AnimationSvg(clip.value(), r, svg_frames, spec->up,
                            "ikopt animate: " + opt.bvh_path + " with " + opt.goals_path);
  }

  // Report.
  std::vector<double> wall, cpu;
  int iterations = 0, best_effort = 0, failed = 0;
  for (const AnimationFrameStats& f : r.frames) {
    wall.push_back(f.solve_us);
    cpu.push_back(f.solve_cpu_us);
    iterations += f.iterations;
    best_effort += f.status == "best-effort" ? 1 : 0;
    failed += f.status == "numerical-failure" ? 1 : 0;
  }
  const int n = static_cast<int>(r.frames.size());
  std::cout << "clip:        " << opt.bvh_path << " (" << clip->num_frames() << " frames, "
            << FormatNumber(1.0 / clip->frame_time, 4) << " Hz, " << clip->num_channels()
            << " channels)\n"
            << "goals:       " << opt.goals_path << " (" << r.goal_names.size() << " goals)\n"
            << "limits:      " << (opt.limits_path.empty() ? "none" : opt.limits_path) << '\n'
            << "masses:      "
            << (opt.masses_path.empty() ? kDefaultSegmentMassTableName : opt.masses_path) << '\n'
            << "solver:      " << (opt.solver.empty() ? spec->solver : opt.solver) << " ("
            << PrioritiesName(spec->solver_options.priorities) << " priorities)\n"
            << "edited:      frames " << r.first_frame << ".." << r.last_frame << " (" << n << ")\n"
            << "status:      " << r.num_converged() << " converged, " << best_effort
            << " best-effort, " << failed << " numerical failure\n"
            << "solve time:  median " << FormatNumber(Percentile(wall, 50), 4) << " us, p99 "
            << FormatNumber(Percentile(wall, 99), 4) << " us (wall); median "
            << FormatNumber(Percentile(cpu, 50), 4) << " us, p99 "
            << FormatNumber(Percentile(cpu, 99), 4) << " us (thread CPU); "
            << FormatNumber(n > 0 ? static_cast<double>(iterations) / n : 0.0, 3)
            << " iterations per frame\n";
  if (!r.contacts.empty()) {
    std::cout << "\nfoot locks (slide = largest distance from where a contact began):\n";
    TextTable t({"goal", "frame", "contacts", "frames in contact", "max slide source (mm)",
                 "max slide output (mm)"});
    const FigureSkeleton src = MakeFigureSkeleton(clip.value());
    for (const auto& [g, contacts] : r.contacts) {
      const AnimationGoal& goal = spec->goals[g];
      const FrameId f = src.skeleton->GetFrame(goal.frame);
      int frames = 0;
      for (const ContactInterval& c : contacts) frames += c.num_frames();
      t.AddRow({r.goal_names[g], goal.frame, std::to_string(contacts.size()),
                std::to_string(frames),
                FormatFixed(1e3 * MaxSlide(clip.value(), src, f, goal.point, contacts), 3),
                FormatFixed(1e3 * MaxSlide(r.clip, src, f, goal.point, contacts), 4)});
    }
    t.Print(std::cout, "  ");
  }
  PrintNotConverged(r.frames, std::cout);
  std::cout << '\n';
  WriteOutputs({{"--out", opt.out_path, bvh_text},
                {"--stats", opt.stats_path, csv_text},
                {"--svg", opt.svg_path, svg_text}});
  ThrowIfFramesFailed(failed, n);
}

}  // namespace

void AddAnimateCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "animate",
      "Edit a BVH clip frame by frame with whole-figure IK: foot locking, reaching, aiming, "
      "balance, posture toward the clip and smoothness (goal file: docs/character.md)");
  cmd->footer(
      "Each frame is solved over all channels at once (root floating), warm-started from the\n"
      "previous frame; every frame's status is converged or best-effort with the reason.\n"
      "Outputs are computed first and written atomically: bad input writes nothing.\n"
      "Example: ikopt animate --bvh ../shared/models/bvh_cmu/131_01.bvh --goals\n"
      "  examples/character/131_01_foot_lock.json --limits data/limits/cmu_limits.json\n"
      "  --out out.bvh --stats out.csv --svg out.svg\n"
      "Exit code: 0 done (best-effort frames are reported, not errors); 1 bad input; 2 bad\n"
      "command line; 3 some frame failed numerically (outputs still written).");
  auto opt = std::make_shared<AnimateCliOptions>();
  cmd->add_option("--bvh", opt->bvh_path, "input clip (BVH)")->required()->type_name("FILE");
  cmd->add_option("--goals", opt->goals_path, "animate goal file (JSON, docs/character.md)")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--out", opt->out_path, "output clip (BVH, same hierarchy)")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--limits", opt->limits_path,
                  "joint limits per joint and channel, degrees (JSON, e.g. "
                  "data/limits/cmu_limits.json)")
      ->type_name("FILE");
  cmd->add_option("--masses", opt->masses_path,
                  "segment-mass table for the balance goal (JSON, io/mass_table_file.h; default: "
                  "the embedded data/masses/de_leva_cmu.json, de Leva 1996 on CMU bone names)")
      ->type_name("FILE");
  cmd->add_option("--stats", opt->stats_path,
                  "per-frame statistics (CSV: frame, solve time, iterations, status, each "
                  "goal's error, largest joint velocity, reason)")
      ->type_name("FILE");
  cmd->add_option("--svg", opt->svg_path,
                  "stick-figure strip (front and side views) of chosen frames, before and after, "
                  "with goal markers")
      ->type_name("FILE");
  cmd->add_option("--frames", opt->frames,
                  "frames drawn by --svg, e.g. 0,120,240 (default: 6 spread over the edited "
                  "range)")
      ->type_name("a,b,c");
  cmd->add_option("--solver", opt->solver,
                  "backend, overriding the goal file's solver.name (default: \"default\")")
      ->type_name("NAME");
  AddPrioritiesOption(*cmd, &opt->priorities,
                      "lexicographic (default): the goals, then the preferences (posture, "
                      "smoothness) within their solutions; weighted: one weighted sum");
  cmd->callback([opt] { RunAnimate(*opt); });
}

}  // namespace ikopt::cli
