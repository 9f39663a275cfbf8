// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// `ikopt retarget --bvh CLIP.bvh --model ROBOT.urdf --map MAP.json --out MOTION.csv
//                 [--stats FILE.csv] [--svg FILE.svg] [--svg-frames a,b,c] [--frames a:b]
//                 [--solver NAME]`:
// plays a BVH clip on a humanoid robot by whole-body IK frame by frame (character/retarget.h;
// map format in docs/retarget.md). The robot gets a floating base above its root link.
//
// Nothing is written half-way: every output is computed in memory first, then written
// atomically (io/atomic_file.h); bad input stops the command before a file is touched.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "character/retarget.h"
#include "io/atomic_file.h"
#include "io/bvh.h"
#include "io/retarget_map_file.h"
#include "io/retarget_motion_file.h"
#include "io/retarget_stats.h"
#include "io/urdf_loader.h"
#include "render/retarget_picture.h"
#include "solver/solver.h"
#include "tools/cli_support.h"
#include "tools/commands.h"

namespace ikopt::cli {
namespace {

struct RetargetCliOptions {
  std::string bvh_path, model_path, map_path, out_path, stats_path, svg_path, svg_frames, frames,
      solver;
  CollisionCliOptions collision;  // --package-path, --srdf, ... (used when the map asks)
};

void RunRetarget(const RetargetCliOptions& opt) {
  Expected<RetargetMap> map = ReadRetargetMapFile(opt.map_path);
  if (!map.ok()) throw CommandError("--map " + map.error());
  BvhReadOptions read;
  read.length_scale = map->bvh_scale;
  Expected<Motion> clip = ReadBvhFile(opt.bvh_path, read);
  if (!clip.ok()) throw CommandError("--bvh " + clip.error());
  if (clip->num_frames() == 0) {
    throw CommandError("--bvh " + opt.bvh_path + ": the clip has no frames (Frames: 0)");
  }
  UrdfOptions uo;
  uo.floating_base = true;
  Expected<Skeleton> robot = LoadUrdfFile(opt.model_path, uo);
  if (!robot.ok()) throw CommandError("--model " + robot.error());
  auto sk = std::make_shared<const Skeleton>(std::move(robot.value()));
  CheckSolverOption(opt.solver);
  RetargetOptions ro;
  ro.solver = opt.solver;
  if (map->self_collision_margin) {
    ModelOptions mo;
    mo.path = opt.model_path;
    mo.floating_base = true;
    CollisionSetup setup = LoadCollision(mo, *sk, opt.collision);
    ro.collision = setup.model;
    ro.allowed = setup.allowed;
  }
  if (!opt.frames.empty()) {
    const std::size_t colon = opt.frames.find(':');
    if (colon == std::string::npos) {
      throw CommandError("--frames " + opt.frames + ": expected a:b (first and last frame)");
    }
    const std::string a = opt.frames.substr(0, colon), b = opt.frames.substr(colon + 1);
    if (!a.empty()) ro.first_frame = ParseFrameNumber(a, "--frames", opt.frames);
    if (!b.empty()) ro.last_frame = ParseFrameNumber(b, "--frames", opt.frames);
  }
  const int first = ro.first_frame.value_or(0);
  const int last = ro.last_frame.value_or(clip->num_frames() - 1);
  if (first < 0 || last >= clip->num_frames() || first > last) {
    throw CommandError("--frames " + opt.frames + ": [" + std::to_string(first) + ", " +
                       std::to_string(last) + "] is not within the clip's frames [0, " +
                       std::to_string(clip->num_frames() - 1) + "]");
  }
  std::vector<int> svg_frames;
  if (!opt.svg_frames.empty()) {
    if (opt.svg_path.empty()) throw CommandError("--svg-frames: only used with --svg");
    for (const int t : ParseFrameList(opt.svg_frames, "--svg-frames")) {
      if (t < first || t > last) {
        throw CommandError("--svg-frames: " + std::to_string(t) +
                           " is outside the retargeted range [" + std::to_string(first) + ", " +
                           std::to_string(last) + "]");
      }
      svg_frames.push_back(t);
    }
  }

  Expected<RetargetResult> run = RetargetClip(clip.value(), sk, opt.model_path, map.value(), ro);
  if (!run.ok()) {
    const std::string& e = run.error();
    if (e.rfind("bvh: ", 0) == 0) throw CommandError("--bvh " + opt.bvh_path + ": " + e.substr(5));
    if (e.rfind("frames: ", 0) == 0) throw CommandError("--" + e);
    throw CommandError("--map " + e);
  }
  const RetargetResult& r = run.value();

  // Every output in memory first.
  const std::string csv_text = RobotMotionCsv(r);
  const std::string stats_text = opt.stats_path.empty() ? "" : RetargetStatsCsv(r);
  std::string svg_text;
  if (!opt.svg_path.empty()) {
    if (svg_frames.empty()) svg_frames = DefaultRetargetSvgFrames(r);
    svg_text = RetargetSvg(clip.value(), r, svg_frames,
                           "ikopt retarget: " + opt.bvh_path + " on " + opt.model_path);
  }

  // Report.
  std::vector<double> wall, cpu;
  int iterations = 0, best_effort = 0, failed = 0;
  for (const RetargetFrameStats& f : r.frames) {
    wall.push_back(f.solve_us);
    cpu.push_back(f.solve_cpu_us);
    iterations += f.iterations;
    best_effort += f.status == "best-effort" ? 1 : 0;
    failed += f.status == "numerical-failure" ? 1 : 0;
  }
  const int n = static_cast<int>(r.frames.size());
  double total_cpu = 0.0;
  for (double c : cpu) total_cpu += c;
  std::cout << "clip:        " << opt.bvh_path << " (" << clip->num_frames() << " frames, "
            << FormatNumber(1.0 / clip->frame_time, 4) << " Hz)\n"
            << "robot:       " << opt.model_path << " + floating base (" << sk->num_dofs()
            << " DOF)\n"
            << "map:         " << opt.map_path << " (" << r.link_names.size() << " links, scale "
            << FormatNumber(r.scale, 4) << ")\n"
            << "solver:      " << (opt.solver.empty() ? map->solver : opt.solver) << " ("
            << PrioritiesName(map->solver_options.priorities) << " priorities)\n"
            << "frames:      " << r.first_frame << ".." << r.last_frame << " (" << n << ")\n"
            << "status:      " << r.num_converged() << " converged, " << best_effort
            << " best-effort, " << failed << " numerical failure\n"
            << "solve time:  median " << FormatNumber(Percentile(wall, 50), 4) << " us, p90 "
            << FormatNumber(Percentile(wall, 90), 4) << " us, p99 "
            << FormatNumber(Percentile(wall, 99), 4) << " us, max "
            << FormatNumber(Percentile(wall, 100), 4) << " us (wall); median "
            << FormatNumber(Percentile(cpu, 50), 4) << " us (thread CPU); "
            << FormatNumber(total_cpu > 0 ? 1e6 * n / total_cpu : 0.0, 4) << " frames/s; "
            << FormatNumber(n > 0 ? static_cast<double>(iterations) / n : 0.0, 3)
            << " iterations per frame\n";
  std::cout << "\ncontacts (slide = largest distance of a locked point from its lock):\n";
  TextTable t({"link", "contacts", "frames in contact", "max slide (mm)"});
  for (size_t i = 0; i < r.link_names.size(); ++i) {
    if (r.contacts[i].empty()) continue;
    int frames = 0;
    for (const ContactInterval& c : r.contacts[i]) frames += c.num_frames();
    double slide = 0.0;
    for (const RetargetFrameStats& f : r.frames) {
      if (std::isfinite(f.contact_slide[i])) slide = std::max(slide, f.contact_slide[i]);
    }
    t.AddRow({r.link_names[i], std::to_string(r.contacts[i].size()), std::to_string(frames),
              FormatFixed(1e3 * slide, 4)});
  }
  t.Print(std::cout, "  ");
  std::cout << "\nquality:     worst contact slide "
            << FormatFixed(1e3 * r.worst_contact_slide(), 4) << " mm; worst floor penetration "
            << FormatFixed(1e3 * r.worst_floor_penetration(), 4) << " mm; worst joint speed "
            << FormatFixed(100.0 * r.worst_speed_ratio(), 2) << " % of its limit; "
            << best_effort + failed << " frames best-effort or failed";
  if (map->self_collision_margin) {
    std::cout << "; closest self pair " << FormatFixed(1e3 * r.min_self_distance(), 2)
              << " mm (margin " << FormatFixed(1e3 * *map->self_collision_margin, 2) << " mm)";
  }
  std::cout << '\n';
  PrintNotConverged(r.frames, std::cout);
  std::cout << '\n';
  WriteOutputs({{"--out", opt.out_path, csv_text},
                {"--stats", opt.stats_path, stats_text},
                {"--svg", opt.svg_path, svg_text}});
  ThrowIfFramesFailed(failed, n);
}

}  // namespace

void AddRetargetCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "retarget",
      "Play a BVH clip on a humanoid robot (URDF): whole-body IK per frame, contacts locked to "
      "the floor, joint limits and speed limits exact (map file: docs/retarget.md)");
  cmd->footer(
      "Each frame solves every robot DOF at once (floating base), warm-started from the previous\n"
      "frame: contact locks and the floor at priority 0, tracking and smoothness at 1.\n"
      "Outputs are computed first and written atomically: bad input writes nothing.\n"
      "Example: ikopt retarget --bvh ../shared/models/bvh_cmu/131_01.bvh --model\n"
      "  ../shared/models/unitree_h1/h1.urdf --map data/retarget/h1_cmu.json --out h1.csv\n"
      "Exit code: 0 done (best-effort frames are reported, not errors); 1 bad input; 2 bad\n"
      "command line; 3 some frame failed numerically (outputs still written).");
  auto opt = std::make_shared<RetargetCliOptions>();
  cmd->add_option("--bvh", opt->bvh_path, "input clip (BVH)")->required()->type_name("FILE");
  cmd->add_option("--model", opt->model_path, "the robot (URDF); a floating base is added")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--map", opt->map_path, "retarget map (JSON, docs/retarget.md)")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--out", opt->out_path,
                  "robot motion (CSV: frame, time, root pose, one column per joint)")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--stats", opt->stats_path,
                  "per-frame statistics (CSV: solve time, iterations, status, each link's "
                  "errors, contact slide, lowest floor point, largest speed ratio, reason)")
      ->type_name("FILE");
  cmd->add_option("--svg", opt->svg_path,
                  "stick figures of chosen frames: the source figure beside the robot")
      ->type_name("FILE");
  cmd->add_option("--svg-frames", opt->svg_frames,
                  "frames drawn by --svg, e.g. 0,200,400 (default: 6 spread over the range)")
      ->type_name("a,b,c");
  cmd->add_option("--frames", opt->frames, "frames retargeted, inclusive (default: all)")
      ->type_name("a:b");
  cmd->add_option("--solver", opt->solver,
                  "backend, overriding the map's solver.name (default: \"default\")")
      ->type_name("NAME");
  AddCollisionOptions(*cmd, &opt->collision);
  cmd->callback([opt] { RunRetarget(*opt); });
}

}  // namespace ikopt::cli
