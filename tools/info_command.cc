// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// `ikopt info [--model FILE] [--floating-base]`: the kinematic tree of a model.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "skeleton/kinematics.h"
#include "tools/cli_support.h"
#include "tools/commands.h"

namespace ikopt::cli {
namespace {

// Depth of each joint in the tree (0: its parent is the root link), memoised so that a chain of
// n joints costs O(n), not O(n²).
std::vector<int> JointDepths(const Skeleton& sk) {
  std::vector<int> joint_of_child(sk.num_frames(), -1);
  for (int j = 0; j < sk.num_joints(); ++j) {
    joint_of_child[sk.joint(JointId{j}).child_frame.value] = j;
  }
  std::vector<int> depth(sk.num_joints(), -1);
  std::vector<int> path;
  for (int j = 0; j < sk.num_joints(); ++j) {
    path.clear();
    int p = j;
    while (p >= 0 && depth[p] < 0) {
      path.push_back(p);
      p = joint_of_child[sk.joint(JointId{p}).parent_frame.value];
    }
    int d = p >= 0 ? depth[p] : -1;
    for (auto it = path.rbegin(); it != path.rend(); ++it) depth[*it] = ++d;
  }
  return depth;
}

// The tree print's indentation: two spaces a level up to kMaxIndent levels; deeper joints
// carry their depth instead, so the text stays linear in the number of joints.
constexpr int kMaxIndent = 24;
std::string Indented(int depth, const std::string& name) {
  if (depth <= kMaxIndent) return std::string(2 * depth, ' ') + name;
  return std::string(2 * kMaxIndent, ' ') + "[depth " + std::to_string(depth) + "] " + name;
}

void PrintInfo(const ModelOptions& options) {
  const std::shared_ptr<const Skeleton> model = LoadModel(options);
  const Skeleton& sk = *model;
  int num_links = 0;
  for (int f = 0; f < sk.num_frames(); ++f) num_links += sk.frame(FrameId{f}).is_link ? 1 : 0;

  std::cout << "model:      " << ModelLabel(options) << '\n'
            << "name:       " << sk.name() << '\n'
            << "root link:  " << sk.frame(sk.root_frame()).name << '\n'
            << "links:      " << num_links << "   user frames: " << sk.num_frames() - num_links
            << "   joints: " << sk.num_joints() << '\n'
            << "total DOF:  " << sk.num_dofs() << '\n'
            << "total mass: " << FormatFixed(sk.TotalMass(), 3) << " kg\n\n";

  // Joints in tree (depth-first) order, indented by depth (up to kMaxIndent levels); one row
  // per DOF they own.
  std::cout << "joints (tree order; limits in rad for rotations, m for translations):\n";
  TextTable joints({"joint", "type", "parent -> child", "dof", "lower", "upper", "unit", "note"});
  const std::vector<int> depth = JointDepths(sk);
  for (int j = 0; j < sk.num_joints(); ++j) {
    const JointInfo& ji = sk.joint(JointId{j});
    const std::string name = Indented(depth[j], ji.name);
    const std::string link =
        sk.frame(ji.parent_frame).name + " -> " + sk.frame(ji.child_frame).name;
    const std::string type = JointTypeName(ji.type);
    if (ji.mimic_leader) {
      joints.AddRow({name, type, link, "-", "", "", "",
                     "mimic: " + FormatNumber(ji.mimic_multiplier) + " * " +
                         sk.joint(*ji.mimic_leader).name + " + " + FormatNumber(ji.mimic_offset)});
      continue;
    }
    if (ji.num_dofs == 0) {
      joints.AddRow({name, type, link, "-", "", "", ""});
      continue;
    }
    for (int k = 0; k < ji.num_dofs; ++k) {
      const int i = ji.first_dof + k;
      std::string dof = std::to_string(i);
      if (ji.num_dofs > 1) dof += " " + sk.dof_name(i);
      const bool first = k == 0;
      joints.AddRow({first ? name : "", first ? type : "", first ? link : "", dof,
                     FormatNumber(sk.lower_limits()[i], 5), FormatNumber(sk.upper_limits()[i], 5),
                     sk.dof_is_translation(i) ? "m" : "rad"});
    }
  }
  joints.Print(std::cout, "  ");

  // End-effector candidates: link frames without a child link, and user frames.
  std::cout << "\nend-effector candidates (leaf frames):\n";
  // Positions at the mid-limit configuration (the default seed) help write goal files by hand.
  {
    Kinematics kin(sk);
    kin.Update(sk.MidConfiguration());
    TextTable filled(
        {"frame", "attached to", "supporting DOF", "world position at mid-limits (m)"});
    for (FrameId f : sk.LeafFrames()) {
      const FrameInfo& fi = sk.frame(f);
      const Eigen::Vector3d p = kin.FramePosition(f);
      filled.AddRow(
          {fi.name, fi.is_link ? "(link)" : sk.frame(fi.parent_link).name,
           std::to_string(sk.SupportingDofs(f).size()) + " DOF",
           FormatFixed(p.x(), 4) + " " + FormatFixed(p.y(), 4) + " " + FormatFixed(p.z(), 4)});
    }
    filled.Print(std::cout, "  ");
  }
}

}  // namespace

void AddInfoCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "info",
      "Print the kinematic tree of a model: joints, types, limits, DOF, mass, end-effector "
      "candidates");
  cmd->footer(
      "Lists every joint in tree order with its type, parent -> child link, DOF index and limits\n"
      "(rad for rotations, m for translations), the total DOF and mass, and the leaf frames\n"
      "(end-effector candidates) with the DOF that move them and their position at mid-limits.");
  auto options = std::make_shared<ModelOptions>();
  AddModelOptions(*cmd, options.get());
  cmd->callback([options] { PrintInfo(*options); });
}

}  // namespace ikopt::cli
