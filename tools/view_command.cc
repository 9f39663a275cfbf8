// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// `ikopt view [--model FILE | --bvh CLIP] [--package-path DIR] [--pose FILE.json |
//             --motion MOTION.csv | --edited EDITED.bvh] [--goals FILE.json] --out PAGE.html`:
// one self-contained HTML page (docs/viewer.md): the viewer bundle (viewer/, embedded at build
// time) and the scene (tools/view_scene.h) in one file, no network needed to open it.
//   --model [--pose]       a robot (collision shapes, else bones) at a pose (`ikopt solve --out`)
//   --model --motion       a robot motion CSV (`ikopt retarget --out`), with a timeline
//   --bvh [--edited]       a clip; with --edited (`ikopt animate --out`) the source in grey and
//                          the edit in colour, overlaid
//   --goals                markers: a goal file (docs/goals.md) with --model, an animate goal
//                          file (docs/character.md) with --bvh
// Everything is read and checked before the page is written (atomically): bad input writes
// nothing.
#include "tools/view_command.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "character/figure.h"
#include "io/animation_file.h"
#include "io/atomic_file.h"
#include "io/bvh.h"
#include "io/default_model.h"
#include "io/goal_file.h"
#include "io/retarget_motion_file.h"
#include "tools/cli_support.h"
#include "tools/commands.h"
#include "tools/view_bundle.h"
#include "tools/view_scene.h"

namespace ikopt::cli {

namespace {

struct ViewCliOptions {
  ModelOptions model;
  std::vector<std::string> package_paths;
  std::string bvh_path, bvh_scale, pose_path, motion_path, edited_path, goals_path, out_path, title;
};

std::string Basename(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

double ParseBvhScale(const std::string& text) {
  if (text.empty()) return 1.0;
  if (text == "cmu") return kCmuLengthScale;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v) || v <= 0) {
    throw CommandError("--bvh-scale " + text + ": expected \"cmu\" or a number > 0 (m per unit)");
  }
  return v;
}

// Configuration within the model's bounds closest to zero.
Eigen::VectorXd ZeroWithinLimits(const Skeleton& sk) {
  Eigen::VectorXd q = sk.ZeroConfiguration();
  return q.cwiseMax(sk.lower_limits()).cwiseMin(sk.upper_limits());
}

nlohmann::json RobotScene(const ViewCliOptions& opt) {
  const std::shared_ptr<const Skeleton> model = LoadModel(opt.model);
  const Skeleton& sk = *model;
  ViewModel view = LoadViewModel(opt.model, sk, opt.package_paths,
                                 !opt.goals_path.empty() && GoalFileNeedsCollision(opt.goals_path));

  Eigen::VectorXd base = ZeroWithinLimits(sk);
  std::unique_ptr<GoalFile> goals;
  if (!opt.goals_path.empty()) {
    GoalFileOptions goal_options;
    goal_options.collision_model = view.collision;
    goal_options.allowed = view.allowed;
    Expected<GoalFile> read = ReadGoalFile(opt.goals_path, model, goal_options);
    if (!read.ok()) throw CommandError("--goals " + OneLine(read.error()));
    goals = std::make_unique<GoalFile>(std::move(read).value());
  }
  std::vector<Eigen::VectorXd> qs;
  std::vector<Eigen::Isometry3d> X_WR;
  double frame_time = 1.0 / 30.0;
  if (!opt.motion_path.empty()) {
    if (opt.model.floating_base) {
      throw CommandError(
          "--motion: the CSV's root columns place the URDF root; do not add "
          "--floating-base");
    }
    // io/retarget_motion_file.h: the format `ikopt retarget --out` writes. The root columns place
    // the URDF root in the world, so the model is loaded without a floating base here.
    Expected<RobotMotion> motion = ReadRobotMotionFile(opt.motion_path);
    if (!motion.ok()) throw CommandError("--motion " + OneLine(motion.error()));
    std::vector<int> dof_of_column;
    for (const std::string& name : motion->dof_names) {
      int dof = -1;
      for (int i = 0; i < sk.num_dofs(); ++i) {
        if (sk.dof_name(i) == name) dof = i;
      }
      if (dof < 0) {
        throw CommandError("--motion " + opt.motion_path + ": column '" + name +
                           "' is not a DOF of model " + sk.name());
      }
      dof_of_column.push_back(dof);
    }
    for (int t = 0; t < motion->num_frames(); ++t) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = motion->root_q[t].normalized().toRotationMatrix();
      X.translation() = motion->root_p[t];
      Eigen::VectorXd q = base;
      for (std::size_t c = 0; c < dof_of_column.size(); ++c) {
        q[dof_of_column[c]] = motion->joints(t, static_cast<int>(c));
      }
      X_WR.push_back(X);
      qs.push_back(q);
    }
    if (qs.empty()) throw CommandError("--motion " + opt.motion_path + ": no frames");
    if (motion->num_frames() > 1) {
      frame_time = (motion->time.back() - motion->time.front()) / (motion->num_frames() - 1);
    }
  } else {
    Eigen::VectorXd q = goals ? goals->problem.seed() : base;
    if (!opt.pose_path.empty()) {
      Expected<Eigen::VectorXd> pose = ReadJointValuesFile(opt.pose_path, sk, q);
      if (!pose.ok()) throw CommandError("--pose " + OneLine(pose.error()));
      q = pose.value();
    }
    qs.push_back(q);
  }
  nlohmann::json scene = SceneHeader(
      opt.title.empty() ? "ikopt view: " + (opt.model.path.empty() ? sk.name() + " (embedded)"
                                                                   : Basename(opt.model.path))
                        : opt.title,
      "z", frame_time);
  std::string subtitle = std::to_string(sk.num_dofs()) + " DOF";
  if (!opt.pose_path.empty()) subtitle += ", pose " + Basename(opt.pose_path);
  if (!opt.motion_path.empty()) {
    subtitle +=
        ", motion " + Basename(opt.motion_path) + " (" + std::to_string(qs.size()) + " frames)";
  }
  if (!opt.goals_path.empty()) subtitle += ", goals " + Basename(opt.goals_path);
  scene["subtitle"] = subtitle;
  scene["figures"].push_back(RobotFigure(view, FramePoses(sk, qs, X_WR)));
  if (goals) scene["markers"] = ProblemMarkersJson(goals->problem, qs.front(), false);
  return scene;
}

nlohmann::json ClipScene(const ViewCliOptions& opt) {
  std::unique_ptr<AnimationSpec> spec;
  BvhReadOptions read;
  read.length_scale = ParseBvhScale(opt.bvh_scale);
  if (!opt.goals_path.empty()) {
    Expected<AnimationSpec> s = ReadAnimationSpecFile(opt.goals_path);
    if (!s.ok()) throw CommandError("--goals " + OneLine(s.error()));
    spec = std::make_unique<AnimationSpec>(std::move(s).value());
    if (opt.bvh_scale.empty()) read.length_scale = spec->bvh_scale;
  }
  Expected<Motion> clip = ReadBvhFile(opt.bvh_path, read);
  if (!clip.ok()) throw CommandError("--bvh " + clip.error());
  if (clip->num_frames() == 0)
    throw CommandError("--bvh " + opt.bvh_path + ": the clip has no frames");
  const FigureSkeleton fig = MakeFigureSkeleton(clip.value());
  auto configurations = [&fig](const Motion& m) {
    std::vector<Eigen::VectorXd> qs;
    for (int t = 0; t < m.num_frames(); ++t) qs.push_back(fig.FrameConfiguration(m, t));
    return qs;
  };
  const std::vector<Eigen::VectorXd> source = configurations(clip.value());
  std::vector<Eigen::VectorXd> edited;
  if (!opt.edited_path.empty()) {
    Expected<Motion> e = ReadBvhFile(opt.edited_path, read);
    if (!e.ok()) throw CommandError("--edited " + e.error());
    bool same = e->num_joints() == clip->num_joints() && e->num_channels() == clip->num_channels();
    for (int j = 0; same && j < clip->num_joints(); ++j) {
      same = e->joints[j].name == clip->joints[j].name;
    }
    if (!same) {
      throw CommandError("--edited " + opt.edited_path + ": its hierarchy differs from --bvh " +
                         opt.bvh_path + " (expected the output of ikopt animate on that clip)");
    }
    edited = configurations(e.value());
  }
  const Eigen::Vector3d up = spec ? spec->up : Eigen::Vector3d::UnitY();
  std::string up_name;
  if (up.isApprox(Eigen::Vector3d::UnitY())) up_name = "y";
  if (up.isApprox(Eigen::Vector3d::UnitZ())) up_name = "z";
  if (up_name.empty()) {
    throw CommandError("--goals " + opt.goals_path +
                       ": up: the viewer draws y-up or z-up clips only");
  }
  nlohmann::json scene = SceneHeader(
      opt.title.empty() ? "ikopt view: " + Basename(opt.bvh_path) +
                              (edited.empty() ? "" : " edited (" + Basename(opt.edited_path) + ")")
                        : opt.title,
      up_name, clip->frame_time);
  scene["subtitle"] = std::to_string(clip->num_frames()) + " frames, " +
                      std::to_string(clip->num_joints()) + " joints" +
                      (edited.empty() ? "" : "; source grey, edited coloured");
  FigureStyle style;
  style.bone_radius = 0.025;
  if (edited.empty()) {
    style.name = style.label = "clip";
    scene["figures"].push_back(
        FigureJson(*fig.skeleton, nullptr, FramePoses(*fig.skeleton, source), style));
  } else {
    style.name = "source";
    style.label = "source (grey)";
    style.ghost = true;
    scene["figures"].push_back(
        FigureJson(*fig.skeleton, nullptr, FramePoses(*fig.skeleton, source), style));
    style.name = "edited";
    style.label = "edited";
    style.ghost = false;
    style.color = "#e6550d";
    scene["figures"].push_back(
        FigureJson(*fig.skeleton, nullptr, FramePoses(*fig.skeleton, edited), style));
  }
  if (spec)
    scene["markers"] = AnimationMarkersJson(*spec, *fig.skeleton, edited.empty() ? source : edited);
  return scene;
}

void RunView(const ViewCliOptions& opt) {
  if (!ViewerBundleAvailable()) throw CommandError(kViewerMissingMessage);
  const bool clip = !opt.bvh_path.empty();
  if (clip && !opt.model.path.empty()) throw CommandError("--bvh: give either --model or --bvh");
  if (clip && (!opt.pose_path.empty() || !opt.motion_path.empty())) {
    throw CommandError(std::string(opt.pose_path.empty() ? "--motion" : "--pose") +
                       ": a robot input (use --model); a clip takes --edited");
  }
  if (!clip && !opt.edited_path.empty())
    throw CommandError("--edited: needs --bvh (the source clip)");
  if (!clip && !opt.bvh_scale.empty()) throw CommandError("--bvh-scale: needs --bvh");
  if (!opt.pose_path.empty() && !opt.motion_path.empty()) {
    throw CommandError("--motion: give either --pose or --motion");
  }
  const nlohmann::json scene = clip ? ClipScene(opt) : RobotScene(opt);
  const std::string page = ViewerPageHtml(scene);
  Expected<bool> written = WriteFileAtomically(opt.out_path, page);
  if (!written.ok()) throw CommandError("--out " + written.error());
  std::cout << "wrote " << opt.out_path << " (" << page.size() / 1024 << " KiB, "
            << scene["figures"].size() << " figure(s), " << scene["markers"].size()
            << " marker(s))\n";
}

}  // namespace

nlohmann::json SceneHeader(const std::string& title, const std::string& up, double frame_time) {
  return {{"format", "ikopt-scene"},
          {"version", 1},
          {"title", title},
          {"up", up},
          {"frame_time", frame_time},
          {"figures", nlohmann::json::array()},
          {"markers", nlohmann::json::array()}};
}

bool GoalFileNeedsCollision(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str().find("\"collision\"") != std::string::npos;
}

ViewModel LoadViewModel(const ModelOptions& model, const Skeleton& skeleton,
                        const std::vector<std::string>& package_paths, bool with_collision) {
  ViewModel view;
  view.label = ModelLabel(model);
  view.skeleton = &skeleton;
  std::string xml;
  std::string base_dir = ".";
  if (model.path.empty()) {
    xml = DefaultModelUrdf();
  } else {
    std::ifstream in(model.path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    xml = ss.str();
    const std::size_t slash = model.path.find_last_of('/');
    base_dir = slash == std::string::npos ? "." : model.path.substr(0, slash);
  }
  Expected<LinkGeometryJson> geometry = UrdfLinkGeometry(
      xml, model.path.empty() ? DefaultModelName() : model.path, base_dir, package_paths);
  if (!geometry.ok()) throw CommandError("--model " + OneLine(geometry.error()));
  view.geometry = std::move(geometry).value();
  if (!view.geometry.missing.empty()) {
    std::cerr << "ikopt: warning: " << view.geometry.missing.size()
              << " mesh file(s) not found or unreadable (first: " << view.geometry.missing.front()
              << "; see --package-path): those links are drawn as bones\n";
  }
  if (with_collision) {
    CollisionCliOptions c;
    c.package_paths = package_paths;
    c.ignore_missing_meshes = true;
    CollisionSetup setup = LoadCollision(model, skeleton, c);
    view.collision = setup.model;
    view.allowed = setup.allowed;
  }
  return view;
}

nlohmann::json RobotFigure(const ViewModel& view, const std::vector<std::vector<float>>& poses) {
  FigureStyle style;
  return FigureJson(*view.skeleton, &view.geometry.shapes, poses, style);
}

void AddViewCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write a self-contained 3D page (HTML) of a model, a pose, a motion or an edited clip");
  cmd->footer(
      "The page needs no network: the viewer (three.js) and the geometry are inside it. Links\n"
      "with URDF collision geometry are drawn with it (meshes as their convex hulls), every\n"
      "joint as a bone. Examples:\n"
      "  ikopt view --goals data/goals/panda_reach.json --pose reach.json --out reach.html\n"
      "  ikopt view --bvh 131_01.bvh --edited out.bvh --goals "
      "examples/character/131_01_whole_figure.json --out edit.html\n"
      "  ikopt view --model h1.urdf --motion h1.csv --out h1.html\n"
      "Exit code: 0 written; 1 bad input (nothing written); 2 bad command line.");
  auto opt = std::make_shared<ViewCliOptions>();
  AddModelOptions(*cmd, &opt->model);
  cmd->add_option("--package-path", opt->package_paths,
                  "directory to resolve package:// meshes (repeatable; also IKOPT_PACKAGE_PATH)")
      ->type_name("DIR");
  cmd->add_option("--bvh", opt->bvh_path, "a BVH clip (instead of --model)")->type_name("CLIP");
  cmd->add_option("--bvh-scale", opt->bvh_scale,
                  "metres per BVH unit: a number or \"cmu\" (default: the animate goal file's "
                  "bvh_scale, else 1)")
      ->type_name("S");
  cmd->add_option("--pose", opt->pose_path,
                  "the robot's pose: a pose file (ikopt solve --out) or {\"dof\": value}")
      ->type_name("FILE.json");
  cmd->add_option("--motion", opt->motion_path,
                  "a robot motion (ikopt retarget --out): frame,time,root_x..root_qw,<DOF>...")
      ->type_name("MOTION.csv");
  cmd->add_option("--edited", opt->edited_path,
                  "the edited clip (ikopt animate --out), overlaid on --bvh")
      ->type_name("EDITED.bvh");
  cmd->add_option("--goals", opt->goals_path,
                  "goal markers: a goal file (with --model) or an animate goal file (with --bvh)")
      ->type_name("FILE.json");
  cmd->add_option("--title", opt->title, "page title")->type_name("TEXT");
  cmd->add_option("--out", opt->out_path, "the page to write")->required()->type_name("PAGE.html");
  cmd->callback([opt] { RunView(*opt); });
}

}  // namespace ikopt::cli
