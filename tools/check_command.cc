// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// `ikopt check [--model FILE] [--floating-base] [--package-path DIR]... [--srdf FILE]
//              [--ignore-missing-meshes] [--pair-samples N] [--keep-default-pairs] [--pose FILE.json]`:
// the collision model of a URDF (links, shapes, pairs checked, pairs disabled and why) and, for
// a pose, every checked pair closer than 5 cm with its signed distance.
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "collision/link_distance.h"
#include "io/goal_file.h"
#include "skeleton/kinematics.h"
#include "tools/cli_support.h"
#include "tools/commands.h"

namespace ikopt::cli {
namespace {

constexpr double kReportDistance = 0.05;  // m: pairs closer than this are listed for a pose

struct CheckOptions {
  ModelOptions model;
  CollisionCliOptions collision;
  std::string pose_path;
};

std::string Place(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d p = X.translation();
  if (X.linear().isIdentity(1e-12) && p.isZero(0.0)) return "";
  return "at (" + FormatNumber(p.x(), 4) + ", " + FormatNumber(p.y(), 4) + ", " +
         FormatNumber(p.z(), 4) + ")" + (X.linear().isIdentity(1e-12) ? "" : " rotated");
}

void RunCheck(const CheckOptions& opt) {
  const std::shared_ptr<const Skeleton> model = LoadModel(opt.model);
  const Skeleton& sk = *model;
  const CollisionSetup setup = LoadCollision(opt.model, sk, opt.collision);
  const CollisionModel& cm = *setup.model;
  const auto checked = setup.allowed.CheckedPairs();

  std::cout << "model:     " << ModelLabel(opt.model) << '\n'
            << "collision: " << cm.num_links() << " links with geometry, " << checked.size()
            << " pairs checked, " << setup.allowed.disabled().size() << " disabled\n\n";
  if (cm.num_links() == 0) {
    std::cout << "(the model has no <collision> elements)\n";
  } else {
    std::cout << "links (shapes in the link frame; m):\n";
    TextTable links({"link", "shape", "placement", "source", "bounding radius"});
    for (const LinkGeometry& g : cm.links()) {
      for (size_t k = 0; k < g.shapes.size(); ++k) {
        const PlacedShape& s = g.shapes[k];
        links.AddRow({k == 0 ? g.link : "", s.shape.Describe(), Place(s.X_LS), s.source,
                      k == 0 ? FormatNumber(g.bounding_radius, 4) : ""});
      }
    }
    links.Print(std::cout, "  ");
  }
  if (!setup.allowed.disabled().empty()) {
    std::cout << "\ndisabled pairs (not checked):\n";
    TextTable disabled({"link", "link", "reason"});
    for (const DisabledPair& d : setup.allowed.disabled()) {
      disabled.AddRow({cm.link(d.a).link, cm.link(d.b).link, DisableReasonName(d.reason)});
    }
    disabled.Print(std::cout, "  ");
  }
  if (!checked.empty()) {
    std::cout << "\nchecked pairs:\n";
    TextTable pairs({"link", "link"});
    for (const auto& [a, b] : checked) pairs.AddRow({cm.link(a).link, cm.link(b).link});
    pairs.Print(std::cout, "  ");
  }
  if (opt.pose_path.empty()) return;

  Expected<Eigen::VectorXd> q = ReadJointValuesFile(opt.pose_path, sk, sk.MidConfiguration());
  if (!q.ok()) throw CommandError("--pose " + q.error());
  Kinematics kin(sk);
  kin.Update(*q);
  struct Close {
    std::string a, b;
    double d;
  };
  std::vector<Close> close;
  for (const auto& [a, b] : checked) {
    const double d = LinkDistance(cm, a, b, kin).distance;
    if (d < kReportDistance) close.push_back({cm.link(a).link, cm.link(b).link, d});
  }
  std::sort(close.begin(), close.end(), [](const Close& x, const Close& y) { return x.d < y.d; });
  std::cout << "\npose " << opt.pose_path << ": " << close.size() << " checked pairs closer than "
            << FormatNumber(kReportDistance) << " m"
            << (close.empty() ? "" : " (negative: penetration depth)") << '\n';
  if (!close.empty()) {
    TextTable t({"link", "link", "distance (m)"});
    for (const Close& c : close) t.AddRow({c.a, c.b, FormatFixed(c.d, 5)});
    t.Print(std::cout, "  ");
  }
}

}  // namespace

void AddCheckCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "check", "Show a model's collision geometry and checked pairs; with --pose, the close pairs");
  cmd->footer(
      "Meshes are reduced to their convex hulls. Pairs are disabled when adjacent (joined by a\n"
      "moving joint), rigid (welded by fixed joints), default (in collision at the default\n"
      "pose: 0, or mid-limits where 0 is outside; --keep-default-pairs keeps them), never or\n"
      "always in collision over --pair-samples random configurations, or listed in the --srdf\n"
      "file.");
  auto opt = std::make_shared<CheckOptions>();
  AddModelOptions(*cmd, &opt->model);
  AddCollisionOptions(*cmd, &opt->collision);
  cmd->add_option("--pose", opt->pose_path,
                  "joint values (a pose file written by solve --out, or {\"dof\": value}); "
                  "DOF not named are at mid-limits")
      ->type_name("FILE");
  cmd->callback([opt] { RunCheck(*opt); });
}

}  // namespace ikopt::cli
