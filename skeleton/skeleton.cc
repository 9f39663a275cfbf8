// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "skeleton/skeleton.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

namespace ikopt {
namespace {

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

bool AllFinite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

void CheckRotation(const Eigen::Matrix3d& R, const std::string& where) {
  if (!R.allFinite()) Fail(where + ": origin rotation is not finite");
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      R.determinant() < 0.0) {
    Fail(where + ": origin rotation is not a proper rotation matrix");
  }
}

Eigen::Vector3d UnitAxis(const Eigen::Vector3d& axis, const std::string& where) {
  if (!axis.allFinite()) Fail(where + ": axis is not finite");
  const double n = axis.norm();
  if (!(n > 1e-12)) Fail(where + ": axis has zero length");
  return axis / n;
}

// Magnitude checks (SkeletonBuilder::kMax*): beyond them forward kinematics could overflow.
std::string Sci(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%g", v);
  return b;
}

void CheckLength(const Eigen::Vector3d& p, const std::string& where, const std::string& what) {
  if (p.cwiseAbs().maxCoeff() > SkeletonBuilder::kMaxLength) {
    Fail(where + ": " + what + " farther than " + Sci(SkeletonBuilder::kMaxLength) + " m");
  }
}

void CheckLimitMagnitude(double v, const std::string& where, const std::string& what) {
  if (std::isfinite(v) && std::abs(v) > SkeletonBuilder::kMaxLimit) {
    Fail(where + ": " + what + " " + Sci(v) + " beyond ±" + Sci(SkeletonBuilder::kMaxLimit) +
         " (leave the limit out for an unbounded joint)");
  }
}

void CheckLimits(double lower, double upper, const std::string& where) {
  if (std::isnan(lower) || std::isnan(upper)) Fail(where + ": limit is NaN");
  CheckLimitMagnitude(lower, where, "lower limit");
  CheckLimitMagnitude(upper, where, "upper limit");
  // [+inf, +inf] or [-inf, -inf] would pass "lower <= upper" yet hold no finite value.
  if (lower == std::numeric_limits<double>::infinity() ||
      upper == -std::numeric_limits<double>::infinity()) {
    Fail(where + ": lower limit +inf or upper limit -inf (empty range)");
  }
  if (lower > upper) {
    Fail(where + ": lower limit " + std::to_string(lower) + " > upper limit " +
         std::to_string(upper));
  }
}

}  // namespace

std::vector<Channel> FloatingJointChannels() {
  std::vector<Channel> channels;
  const char* translations[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    Channel c;
    c.translation = true;
    c.axis = Eigen::Vector3d::Unit(k);
    c.suffix = translations[k];
    channels.push_back(c);
  }
  const char* rotations[3] = {"rz", "ry", "rx"};
  for (int k = 0; k < 3; ++k) {
    Channel c;
    c.axis = Eigen::Vector3d::Unit(2 - k);
    c.suffix = rotations[k];
    channels.push_back(c);
  }
  return channels;
}

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kFixed:
      return "fixed";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kBall:
      return "ball";
    case JointType::kFloating:
      return "floating";
    case JointType::kChannels:
      return "channels";
  }
  return "unknown";
}

std::vector<Channel> EulerChannels(const std::string& order) {
  if (order.size() != 3) Fail("euler order '" + order + "': expected three axes such as ZYX");
  std::vector<Channel> channels;
  for (char c : order) {
    Channel ch;
    switch (c) {
      case 'X':
      case 'x':
        ch.axis = Eigen::Vector3d::UnitX();
        ch.suffix = "Xrotation";
        break;
      case 'Y':
      case 'y':
        ch.axis = Eigen::Vector3d::UnitY();
        ch.suffix = "Yrotation";
        break;
      case 'Z':
      case 'z':
        ch.axis = Eigen::Vector3d::UnitZ();
        ch.suffix = "Zrotation";
        break;
      default:
        Fail("euler order '" + order + "': unknown axis '" + std::string(1, c) + "'");
    }
    channels.push_back(ch);
  }
  return channels;
}

// ---- Skeleton -------------------------------------------------------------------------------

Eigen::VectorXd Skeleton::MidConfiguration() const {
  Eigen::VectorXd q(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) {
    q[i] = (std::isfinite(lower_[i]) && std::isfinite(upper_[i]))
               ? 0.5 * lower_[i] + 0.5 * upper_[i]  // (lower + upper) / 2 could overflow
               : 0.0;
    if (!std::isfinite(lower_[i]) && std::isfinite(upper_[i])) q[i] = std::min(0.0, upper_[i]);
    if (std::isfinite(lower_[i]) && !std::isfinite(upper_[i])) q[i] = std::max(0.0, lower_[i]);
  }
  return q;
}

std::optional<FrameId> Skeleton::FindFrame(const std::string& name) const {
  auto it = frame_index_.find(name);
  if (it == frame_index_.end()) return std::nullopt;
  return FrameId{it->second};
}

std::optional<JointId> Skeleton::FindJoint(const std::string& name) const {
  auto it = joint_index_.find(name);
  if (it == joint_index_.end()) return std::nullopt;
  return JointId{it->second};
}

std::optional<int> Skeleton::FindDof(const std::string& name) const {
  auto it = dof_index_.find(name);
  if (it == dof_index_.end()) return std::nullopt;
  return it->second;
}

FrameId Skeleton::GetFrame(const std::string& name, const std::string& field) const {
  if (auto f = FindFrame(name)) return *f;
  Fail(field + ": unknown frame '" + name + "' in skeleton '" + name_ + "'");
}

JointId Skeleton::GetJoint(const std::string& name, const std::string& field) const {
  if (auto j = FindJoint(name)) return *j;
  Fail(field + ": unknown joint '" + name + "' in skeleton '" + name_ + "'");
}

int Skeleton::GetDof(const std::string& name, const std::string& field) const {
  if (auto d = FindDof(name)) return *d;
  Fail(field + ": unknown joint or DOF '" + name + "' in skeleton '" + name_ + "'");
}

std::vector<FrameId> Skeleton::LeafFrames() const {
  std::vector<bool> has_child(frames_.size(), false);
  for (const JointInfo& j : joints_) has_child[j.parent_frame.value] = true;
  std::vector<FrameId> leaves;
  for (int f = 0; f < num_frames(); ++f) {
    if (!frames_[f].is_link || !has_child[f]) leaves.push_back(FrameId{f});
  }
  return leaves;
}

std::vector<int> Skeleton::SupportingDofs(FrameId frame) const {
  std::vector<int> dofs;
  for (int s = frames_.at(frame.value).segment; s >= 0; s = segments_[s].parent) {
    if (segments_[s].dof >= 0) dofs.push_back(segments_[s].dof);
  }
  std::sort(dofs.begin(), dofs.end());
  dofs.erase(std::unique(dofs.begin(), dofs.end()), dofs.end());
  return dofs;
}

std::vector<int> Skeleton::DofsBetween(FrameId base, FrameId tip) const {
  const int sb = frames_.at(base.value).segment;
  const int st = frames_.at(tip.value).segment;
  if (!IsAncestorSegment(sb, st)) {
    Fail("chain: frame '" + frames_[base.value].name + "' is not an ancestor of frame '" +
         frames_[tip.value].name + "'");
  }
  std::vector<int> dofs;
  for (int s = st; s > sb; s = segments_[s].parent) {
    if (segments_[s].dof >= 0) dofs.push_back(segments_[s].dof);
  }
  std::sort(dofs.begin(), dofs.end());
  dofs.erase(std::unique(dofs.begin(), dofs.end()), dofs.end());
  return dofs;
}

double Skeleton::TotalMass() const {
  double m = 0.0;
  for (const Segment& s : segments_) m += s.mass;
  return m;
}

double Skeleton::SubtreeMass(FrameId root) const {
  const int r = frames_.at(root.value).segment;
  double m = 0.0;
  for (int s = r; s < r + segments_[r].subtree_size; ++s) m += segments_[s].mass;
  return m;
}

// ---- SkeletonBuilder ------------------------------------------------------------------------

SkeletonBuilder& SkeletonBuilder::AddLink(const std::string& name, const Inertial& inertial) {
  links_.push_back({name, inertial});
  return *this;
}

SkeletonBuilder& SkeletonBuilder::AddJoint(const JointSpec& spec) {
  joints_.push_back(spec);
  return *this;
}

SkeletonBuilder& SkeletonBuilder::AddFrame(const std::string& name, const std::string& link,
                                           const Eigen::Isometry3d& X_LF) {
  user_frames_.push_back({name, link, X_LF});
  return *this;
}

SkeletonBuilder& SkeletonBuilder::AddFloatingBase(const std::string& joint_name,
                                                  const std::string& world_name) {
  floating_base_ = std::make_pair(joint_name, world_name);
  return *this;
}

Skeleton SkeletonBuilder::Build() const {
  std::vector<Link> links = links_;
  std::vector<JointSpec> joints = joints_;
  if (links.empty()) Fail("skeleton '" + name_ + "': no links");

  std::unordered_map<std::string, int> link_index;
  for (int i = 0; i < static_cast<int>(links.size()); ++i) {
    const Link& l = links[i];
    if (l.name.empty()) Fail("link #" + std::to_string(i) + ": empty name");
    if (!link_index.emplace(l.name, i).second) Fail("link '" + l.name + "': duplicate name");
    if (!std::isfinite(l.inertial.mass) || l.inertial.mass < 0.0 || !l.inertial.p_LC.allFinite()) {
      Fail("link '" + l.name + "': inertial mass must be finite and >= 0, centre finite");
    }
    if (l.inertial.mass > kMaxMass) {
      Fail("link '" + l.name + "': inertial mass above " + Sci(kMaxMass) + " kg");
    }
    CheckLength(l.inertial.p_LC, "link '" + l.name + "'", "inertial centre");
  }

  // Find the root before adding an optional floating base.
  std::vector<int> parent_joint(links.size(), -1);
  std::unordered_map<std::string, int> joint_index;
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
    const JointSpec& js = joints[j];
    const std::string where = "joint '" + js.name + "'";
    if (js.name.empty()) Fail("joint #" + std::to_string(j) + ": empty name");
    if (!joint_index.emplace(js.name, j).second) Fail(where + ": duplicate name");
    auto pit = link_index.find(js.parent_link);
    if (pit == link_index.end()) Fail(where + ": parent link '" + js.parent_link + "' not found");
    auto cit = link_index.find(js.child_link);
    if (cit == link_index.end()) Fail(where + ": child link '" + js.child_link + "' not found");
    if (pit->second == cit->second) Fail(where + ": parent and child are the same link");
    if (parent_joint[cit->second] >= 0) {
      Fail(where + ": link '" + js.child_link + "' already has parent joint '" +
           joints[parent_joint[cit->second]].name + "'");
    }
    parent_joint[cit->second] = j;
  }
  std::vector<int> roots;
  for (int i = 0; i < static_cast<int>(links.size()); ++i) {
    if (parent_joint[i] < 0) roots.push_back(i);
  }
  if (roots.empty()) Fail("skeleton '" + name_ + "': every link has a parent (cycle)");
  if (roots.size() > 1) {
    Fail("skeleton '" + name_ + "': several root links ('" + links[roots[0]].name + "', '" +
         links[roots[1]].name + "'); a skeleton is one tree");
  }
  if (floating_base_) {
    const auto& [jname, wname] = *floating_base_;
    if (link_index.count(wname)) Fail("floating base: link '" + wname + "' already exists");
    if (joint_index.count(jname)) Fail("floating base: joint '" + jname + "' already exists");
    JointSpec fb;
    fb.name = jname;
    fb.type = JointType::kFloating;
    fb.parent_link = wname;
    fb.child_link = links[roots[0]].name;
    fb.channels = FloatingJointChannels();
    links.insert(links.begin(), Link{wname, {}});
    for (auto& [n, i] : link_index) ++i;
    link_index[wname] = 0;
    parent_joint.insert(parent_joint.begin(), -1);
    joints.push_back(fb);
    joint_index[jname] = static_cast<int>(joints.size()) - 1;
    parent_joint[link_index[fb.child_link]] = static_cast<int>(joints.size()) - 1;
    roots = {0};
  }

  // Children lists (in joint declaration order, for a deterministic layout).
  std::vector<std::vector<int>> child_joints(links.size());
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
    child_joints[link_index[joints[j].parent_link]].push_back(j);
  }

  // Validate joint contents and expand into channels.
  struct Expanded {
    std::vector<Channel> channels;  // motions; empty for fixed
  };
  std::vector<Expanded> expanded(joints.size());
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
    const JointSpec& js = joints[j];
    const std::string where = "joint '" + js.name + "'";
    if (!AllFinite(js.X_PJ)) Fail(where + ": origin is not finite (NaN or Inf)");
    CheckRotation(js.X_PJ.linear(), where);
    CheckLength(js.X_PJ.translation(), where, "origin");
    Expanded& e = expanded[j];
    switch (js.type) {
      case JointType::kFixed:
        break;
      case JointType::kRevolute:
      case JointType::kContinuous:
      case JointType::kPrismatic: {
        Channel c;
        c.translation = js.type == JointType::kPrismatic;
        c.axis = UnitAxis(js.axis, where);
        if (js.type != JointType::kContinuous) {
          CheckLimits(js.lower, js.upper, where);
          c.lower = js.lower;
          c.upper = js.upper;
        }
        if (!(js.max_speed > 0.0)) Fail(where + ": speed limit must be > 0");
        c.max_speed = js.max_speed;
        e.channels.push_back(c);
        break;
      }
      case JointType::kBall:
      case JointType::kFloating:
      case JointType::kChannels: {
        if (js.type == JointType::kBall &&
            (js.channels.size() != 3 ||
             std::any_of(js.channels.begin(), js.channels.end(),
                         [](const Channel& c) { return c.translation; }))) {
          Fail(where + ": a ball joint needs exactly three rotation channels");
        }
        if (js.type == JointType::kFloating &&
            (js.channels.size() != 6 ||
             std::count_if(js.channels.begin(), js.channels.end(),
                           [](const Channel& c) { return c.translation; }) != 3)) {
          Fail(where + ": a floating joint needs three translation and three rotation channels");
        }
        if (js.channels.empty()) Fail(where + ": no channels");
        std::unordered_map<std::string, int> seen;
        for (const Channel& c0 : js.channels) {
          Channel c = c0;
          c.axis = UnitAxis(c0.axis, where + " channel '" + c0.suffix + "'");
          CheckLimits(c.lower, c.upper, where + " channel '" + c0.suffix + "'");
          if (c.suffix.empty()) Fail(where + ": channel without a name suffix");
          if (!(c.max_speed > 0.0)) {
            Fail(where + " channel '" + c0.suffix + "': speed limit must be > 0");
          }
          if (seen[c.suffix]++) Fail(where + ": duplicate channel '" + c.suffix + "'");
          e.channels.push_back(c);
        }
        break;
      }
    }
    if (!js.mimic_joint.empty()) {
      if (e.channels.size() != 1) Fail(where + ": only single-DOF joints can mimic");
      auto mit = joint_index.find(js.mimic_joint);
      if (mit == joint_index.end()) {
        Fail(where + ": mimic joint '" + js.mimic_joint + "' not found");
      }
      if (!std::isfinite(js.mimic_multiplier) || !std::isfinite(js.mimic_offset)) {
        Fail(where + ": mimic multiplier/offset not finite");
      }
      CheckLimitMagnitude(js.mimic_multiplier, where, "mimic multiplier");
      CheckLimitMagnitude(js.mimic_offset, where, "mimic offset");
    }
  }

  // Resolve mimic chains to a DOF-owning leader: value = a * leader + b.
  std::vector<int> leader(joints.size(), -1);
  std::vector<double> mult(joints.size(), 1.0), off(joints.size(), 0.0);
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
    int cur = j;
    double a = 1.0, b = 0.0;
    int steps = 0;
    while (!joints[cur].mimic_joint.empty()) {
      const JointSpec& js = joints[cur];
      b = a * js.mimic_offset + b;
      a = a * js.mimic_multiplier;
      cur = joint_index[js.mimic_joint];
      if (++steps > static_cast<int>(joints.size())) {
        Fail("joint '" + joints[j].name + "': mimic cycle");
      }
    }
    if (cur != j) {
      if (expanded[cur].channels.size() != 1) {
        Fail("joint '" + joints[j].name + "': mimic leader '" + joints[cur].name +
             "' is not a single-DOF joint");
      }
      leader[j] = cur;
      mult[j] = a;
      off[j] = b;
    }
  }

  Skeleton sk;
  sk.name_ = name_;

  // Frames: links in DFS pre-order; joints in the same order (joint of each non-root link).
  std::vector<int> link_order;
  std::vector<int> joint_order;  // joint index in the order links are visited
  {
    std::vector<int> stack = {roots[0]};
    std::vector<bool> visited(links.size(), false);
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      if (visited[l]) Fail("skeleton '" + name_ + "': cycle through link '" + links[l].name + "'");
      visited[l] = true;
      link_order.push_back(l);
      if (parent_joint[l] >= 0) joint_order.push_back(parent_joint[l]);
      const auto& cj = child_joints[l];
      for (auto it = cj.rbegin(); it != cj.rend(); ++it) {
        stack.push_back(link_index[joints[*it].child_link]);
      }
    }
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      if (!visited[l]) Fail("link '" + links[l].name + "': not connected to the root (cycle)");
    }
  }

  std::vector<int> link_frame(links.size(), -1);
  for (int l : link_order) {
    link_frame[l] = static_cast<int>(sk.frames_.size());
    FrameInfo f;
    f.name = links[l].name;
    f.is_link = true;
    f.parent_link = FrameId{link_frame[l]};
    sk.frames_.push_back(f);
  }
  std::vector<int> joint_id(joints.size(), -1);
  for (int j : joint_order) {
    joint_id[j] = static_cast<int>(sk.joints_.size());
    JointInfo ji;
    ji.name = joints[j].name;
    ji.type = joints[j].type;
    ji.parent_frame = FrameId{link_frame[link_index[joints[j].parent_link]]};
    ji.child_frame = FrameId{link_frame[link_index[joints[j].child_link]]};
    sk.joints_.push_back(ji);
  }
  // DOF assignment in joint order (leaders before followers is not required).
  std::vector<double> lower, upper, max_speed;
  for (int j : joint_order) {
    if (leader[j] >= 0) continue;
    JointInfo& ji = sk.joints_[joint_id[j]];
    const auto& ch = expanded[j].channels;
    if (ch.empty()) continue;
    ji.first_dof = static_cast<int>(sk.dof_names_.size());
    ji.num_dofs = static_cast<int>(ch.size());
    for (const Channel& c : ch) {
      const std::string dn =
          (joints[j].type == JointType::kBall || joints[j].type == JointType::kFloating ||
           joints[j].type == JointType::kChannels)
              ? joints[j].name + "_" + c.suffix
              : joints[j].name;
      if (sk.dof_index_.count(dn))
        Fail("joint '" + joints[j].name + "': DOF name '" + dn + "' clashes with another DOF");
      sk.dof_index_[dn] = static_cast<int>(sk.dof_names_.size());
      sk.dof_names_.push_back(dn);
      sk.dof_joint_.push_back(JointId{joint_id[j]});
      sk.dof_is_translation_.push_back(c.translation);
      lower.push_back(c.lower);
      upper.push_back(c.upper);
      max_speed.push_back(c.max_speed);
    }
  }
  for (int j : joint_order) {
    if (leader[j] < 0) continue;
    JointInfo& ji = sk.joints_[joint_id[j]];
    ji.mimic_leader = JointId{joint_id[leader[j]]};
    ji.mimic_multiplier = mult[j];
    ji.mimic_offset = off[j];
  }
  sk.lower_ = Eigen::Map<Eigen::VectorXd>(lower.data(), lower.size());
  sk.upper_ = Eigen::Map<Eigen::VectorXd>(upper.data(), upper.size());
  sk.max_speed_ = Eigen::Map<Eigen::VectorXd>(max_speed.data(), max_speed.size());

  // Segments in DFS pre-order: each link's joint expands into 1..k segments (a fixed joint
  // and a joint whose first segment carries the origin give one segment per channel).
  std::vector<int> link_segment(links.size(), -1);
  for (int l : link_order) {
    const int pj = parent_joint[l];
    if (pj < 0) {
      Segment root;
      root.parent = -1;
      sk.segments_.push_back(root);
      link_segment[l] = 0;
    } else {
      const JointSpec& js = joints[pj];
      int parent_seg = link_segment[link_index[js.parent_link]];
      const auto& ch = expanded[pj].channels;
      const int n = std::max<int>(1, static_cast<int>(ch.size()));
      for (int k = 0; k < n; ++k) {
        Segment s;
        s.parent = parent_seg;
        s.joint = JointId{joint_id[pj]};
        if (k == 0) {
          s.R_PJ = js.X_PJ.linear();
          s.p_PJ = js.X_PJ.translation();
        }
        if (!ch.empty()) {
          s.motion = ch[k].translation ? Segment::Motion::kTranslation : Segment::Motion::kRotation;
          s.axis = ch[k].axis;
          if (leader[pj] >= 0) {
            s.dof = sk.joints_[joint_id[leader[pj]]].first_dof;
            s.multiplier = mult[pj];
            s.offset = off[pj];
          } else {
            s.dof = sk.joints_[joint_id[pj]].first_dof + k;
          }
        }
        parent_seg = static_cast<int>(sk.segments_.size());
        sk.segments_.push_back(s);
      }
      link_segment[l] = parent_seg;
    }
    Segment& ls = sk.segments_[link_segment[l]];
    ls.mass = links[l].inertial.mass;
    ls.p_SC = links[l].inertial.p_LC;
    sk.frames_[link_frame[l]].segment = link_segment[l];
  }
  // Pre-order holds because links are visited depth first and each joint's segments are
  // appended right before its child's descendants. Subtree sizes and motion parents:
  for (int s = sk.num_segments() - 1; s >= 0; --s) {
    const int p = sk.segments_[s].parent;
    if (p >= 0) sk.segments_[p].subtree_size += sk.segments_[s].subtree_size;
  }
  for (int s = 0; s < sk.num_segments(); ++s) {
    const int p = sk.segments_[s].parent;
    if (p < 0) continue;
    sk.segments_[s].motion_parent = sk.segments_[p].dof >= 0 ? p : sk.segments_[p].motion_parent;
  }

  for (int f = 0; f < sk.num_frames(); ++f) sk.frame_index_[sk.frames_[f].name] = f;
  for (const UserFrame& uf : user_frames_) {
    const std::string where = "frame '" + uf.name + "'";
    if (uf.name.empty()) Fail("frame: empty name");
    if (sk.frame_index_.count(uf.name)) Fail(where + ": name already used by another frame");
    auto lit = sk.frame_index_.find(uf.link);
    if (lit == sk.frame_index_.end() || !sk.frames_[lit->second].is_link) {
      Fail(where + ": link '" + uf.link + "' not found");
    }
    if (!AllFinite(uf.X_LF)) Fail(where + ": pose is not finite");
    CheckRotation(uf.X_LF.linear(), where);
    CheckLength(uf.X_LF.translation(), where, "pose");
    FrameInfo fi;
    fi.name = uf.name;
    fi.is_link = false;
    fi.parent_link = FrameId{lit->second};
    fi.X_LF = uf.X_LF;
    fi.segment = sk.frames_[lit->second].segment;
    sk.frame_index_[uf.name] = sk.num_frames();
    sk.frames_.push_back(fi);
  }
  for (int j = 0; j < sk.num_joints(); ++j) sk.joint_index_[sk.joints_[j].name] = j;
  return sk;
}

}  // namespace ikopt
