// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "skeleton/kinematics.h"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <cmath>
#include <limits>

#include "skeleton/sin_cos.h"

namespace ikopt {
namespace {

// Rotation by an angle of cosine c and sine s about a unit axis (Rodrigues); coordinate axes
// take the fast path in Update.
inline Eigen::Matrix3d AxisRotation(const Eigen::Vector3d& a, double c, double s) {
  const double t = 1.0 - c;
  Eigen::Matrix3d R;
  R << t * a.x() * a.x() + c, t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), t * a.y() * a.y() + c, t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), t * a.z() * a.z() + c;
  return R;
}

}  // namespace

void Kinematics::FindQuarterTurns(const Eigen::Matrix3d& R, SegmentShape* shape) {
  constexpr double kTol = 4.0 * std::numeric_limits<double>::epsilon();
  int used = 0;  // bit k: some column is ±e_k
  for (int j = 0; j < 3; ++j) {
    int k_one = -1;
    for (int k = 0; k < 3; ++k) {
      const double v = R(k, j);
      if (std::abs(std::abs(v) - 1.0) <= kTol) {
        if (k_one >= 0) return;
        k_one = k;
      } else if (std::abs(v) > kTol) {
        return;
      }
    }
    if (k_one < 0 || (used & (1 << k_one))) return;
    used |= 1 << k_one;
    shape->perm[j] = k_one;
    shape->sign[j] = R(k_one, j) > 0.0 ? 1.0 : -1.0;
  }
  shape->quarter_turns = true;
}

Kinematics::Kinematics(const Skeleton& skeleton)
    : skeleton_(&skeleton),
      q_(Eigen::VectorXd::Zero(skeleton.num_dofs())),
      R_WS_(skeleton.num_segments(), Eigen::Matrix3d::Identity()),
      p_WS_(skeleton.num_segments(), Eigen::Vector3d::Zero()),
      axis_W_(skeleton.num_segments(), Eigen::Vector3d::UnitZ()),
      shape_(skeleton.num_segments()) {
  for (int s = 0; s < skeleton.num_segments(); ++s) {
    const Segment& seg = skeleton.segment(s);
    shape_[s].identity_placement = seg.R_PJ == Eigen::Matrix3d::Identity();
    if (!shape_[s].identity_placement) FindQuarterTurns(seg.R_PJ, &shape_[s]);
    for (int k = 0; k < 3; ++k) {
      if (seg.axis == Eigen::Vector3d::Unit(k)) shape_[s].axis = k, shape_[s].axis_sign = 1.0;
      if (seg.axis == -Eigen::Vector3d::Unit(k)) shape_[s].axis = k, shape_[s].axis_sign = -1.0;
    }
    if (shape_[s].axis >= 0) {
      shape_[s].axis_a = (shape_[s].axis + 1) % 3;
      shape_[s].axis_b = (shape_[s].axis + 2) % 3;
    }
  }
  SetActiveFrames({});
  Update(q_);
}

void Kinematics::SetActiveFrames(const std::vector<FrameId>& frames) {
  const int n = skeleton_->num_segments();
  std::vector<char>& need = need_;
  need.assign(n, frames.empty() ? 1 : 0);
  for (FrameId f : frames) {
    for (int s = skeleton_->frame(f).segment; s >= 0 && !need[s]; s = skeleton_->segment(s).parent) {
      need[s] = 1;
    }
  }
  Plan();
}

void Kinematics::SetHeldDofs(const std::vector<int>& dofs) {
  held_.assign(skeleton_->num_dofs(), 0);
  for (const int d : dofs) {
    if (d >= 0 && d < skeleton_->num_dofs()) held_[d] = 1;
  }
  Plan();
}

void Kinematics::Plan() {
  const int n = skeleton_->num_segments();
  const std::vector<Segment>& segs = skeleton_->segments();
  const bool any_held = std::find(held_.begin(), held_.end(), char{1}) != held_.end();
  active_.clear();
  rotating_.clear();
  moving_.clear();
  rotating_moving_.clear();
  held_read_.clear();
  // placed_by_held[s]: every DOF from the root to s is held (pre-order: parents come first).
  std::vector<char>& placed_by_held = placed_;
  placed_by_held.assign(n, 0);
  for (int s = 0; s < n; ++s) {
    const Segment& seg = segs[s];
    const bool parent_held = seg.parent < 0 || placed_by_held[seg.parent];
    placed_by_held[s] = any_held && parent_held && (seg.dof < 0 || held_[seg.dof]);
    if (!need_[s]) continue;
    const bool rotating = seg.dof >= 0 && seg.motion == Segment::Motion::kRotation;
    active_.push_back(s);
    if (rotating) rotating_.push_back(s);
    if (placed_by_held[s]) {
      if (seg.dof >= 0) held_read_.push_back(seg.dof);
    } else {
      moving_.push_back(s);
      if (rotating) rotating_moving_.push_back(s);
    }
  }
  held_q_.assign(held_read_.size(), 0.0);
  held_valid_ = false;
  angle_.resize(rotating_.size());
  sin_.resize(rotating_.size());
  cos_.resize(rotating_.size());
}

// One pass over `segments` (pre-order) with the angles of `rotating` (their rotating ones).
// Inlined into Update's two calls: as a call it cost iiwa14 and UR5e 0.5 % more instructions
// a solve than the single loop before it (callgrind, `ikopt bench`).
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void Kinematics::Pass(const std::vector<int>& segments, const std::vector<int>& rotating) {
  const std::vector<Segment>& segs = skeleton_->segments();
  const int num_rotating = static_cast<int>(rotating.size());
  for (int j = 0; j < num_rotating; ++j) {
    const Segment& seg = segs[rotating[j]];
    angle_[j] = seg.multiplier * q_[seg.dof] + seg.offset;
  }
  SinCosMany(angle_.data(), sin_.data(), cos_.data(), num_rotating);
  int j = 0;  // the next rotating segment's angle
  for (const int s : segments) {
    const Segment& seg = segs[s];
    const SegmentShape& shape = shape_[s];
    Eigen::Matrix3d& R = R_WS_[s];
    Eigen::Vector3d& p = p_WS_[s];
    if (seg.parent < 0) {
      R = seg.R_PJ;
      p = seg.p_PJ;
    } else {
      const Eigen::Matrix3d& Rp = R_WS_[seg.parent];
      if (shape.identity_placement) {
        R = Rp;
      } else if (shape.quarter_turns) {
        for (int c = 0; c < 3; ++c) R.col(c) = shape.sign[c] * Rp.col(shape.perm[c]);
      } else {
        R.noalias() = Rp * seg.R_PJ;
      }
      p.noalias() = Rp * seg.p_PJ;
      p += p_WS_[seg.parent];
    }
    if (seg.dof < 0) continue;
    if (seg.motion == Segment::Motion::kTranslation) {
      const double v = seg.multiplier * q_[seg.dof] + seg.offset;
      axis_W_[s].noalias() = R * seg.axis;
      p += v * axis_W_[s];
      continue;
    }
    const double c = cos_[j];
    double sn = sin_[j];
    ++j;
    if (shape.axis >= 0) {
      // Rotation about a coordinate axis k of the segment frame: only the two other columns
      // of R change (R · R_k(v)), the axis column is the world axis.
      // A rotation about −e_k by v is a rotation about +e_k by −v.
      const int k = shape.axis, a = shape.axis_a, b = shape.axis_b;
      sn *= shape.axis_sign;
      const Eigen::Vector3d ca = R.col(a), cb = R.col(b);
      R.col(a) = c * ca + sn * cb;
      R.col(b) = c * cb - sn * ca;
      axis_W_[s] = shape.axis_sign * R.col(k);
    } else {
      axis_W_[s].noalias() = R * seg.axis;
      const Eigen::Matrix3d Rj = R * AxisRotation(seg.axis, c, sn);
      R = Rj;
    }
  }
}

void Kinematics::Update(const Eigen::Ref<const Eigen::VectorXd>& q) {
  assert(q.size() == skeleton_->num_dofs());
  q_ = q;
  mass_sums_valid_ = false;
  // The segments placed by held DOF alone keep their poses while those values keep their
  // bits (the same pass would give the same bits); otherwise the whole active set again.
  bool same = held_valid_;
  for (size_t i = 0; same && i < held_read_.size(); ++i) {
    same = std::memcmp(&held_q_[i], &q_[held_read_[i]], sizeof(double)) == 0;
  }
  if (same) {
    Pass(moving_, rotating_moving_);
    return;
  }
  Pass(active_, rotating_);
  for (size_t i = 0; i < held_read_.size(); ++i) held_q_[i] = q_[held_read_[i]];
  held_valid_ = true;
}

Eigen::Isometry3d Kinematics::FramePose(FrameId frame) const {
  const FrameInfo& f = skeleton_->frame(frame);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R_WS_[f.segment];
  X.translation() = p_WS_[f.segment];
  if (!f.is_link) X = X * f.X_LF;
  return X;
}

Eigen::Vector3d Kinematics::FramePosition(FrameId frame) const {
  const FrameInfo& f = skeleton_->frame(frame);
  if (f.is_link) return p_WS_[f.segment];
  return p_WS_[f.segment] + R_WS_[f.segment] * f.X_LF.translation();
}

Eigen::Matrix3d Kinematics::FrameRotation(FrameId frame) const {
  const FrameInfo& f = skeleton_->frame(frame);
  if (f.is_link) return R_WS_[f.segment];
  return R_WS_[f.segment] * f.X_LF.linear();
}

Eigen::Vector3d Kinematics::PointPosition(FrameId frame, const Eigen::Vector3d& p_F) const {
  const FrameInfo& f = skeleton_->frame(frame);
  const Eigen::Vector3d p_S = f.is_link ? p_F : Eigen::Vector3d(f.X_LF * p_F);
  return p_WS_[f.segment] + R_WS_[f.segment] * p_S;
}

void Kinematics::AddPointJacobian(FrameId frame, const Eigen::Vector3d& p_W,
                                  Eigen::Ref<Eigen::MatrixXd> J, double scale) const {
  const std::vector<Segment>& segs = skeleton_->segments();
  int s = skeleton_->frame(frame).segment;
  if (segs[s].dof < 0) s = segs[s].motion_parent;
  for (; s >= 0; s = segs[s].motion_parent) {
    const Segment& seg = segs[s];
    const double k = scale * seg.multiplier;
    if (seg.motion == Segment::Motion::kRotation) {
      J.col(seg.dof) += k * axis_W_[s].cross(p_W - p_WS_[s]);
    } else {
      J.col(seg.dof) += k * axis_W_[s];
    }
  }
}

void Kinematics::AddFrameJacobian(FrameId frame, const Eigen::Vector3d& p_W,
                                  Eigen::Ref<Eigen::MatrixXd> J) const {
  // I ω = ω to the bit (1·x + 0·y + 0·z = x for finite entries; a zero's sign is lost in the
  // sum into the zeroed J either way). The linear rows are (m a) × (p − p_j): m (a × (p − p_j))
  // to the bit for a mimic multiplier m = ±1 or another power of two.
  AddFrameJacobian(frame, p_W, Eigen::Matrix3d::Identity(), J);
}

void Kinematics::AddFrameJacobian(FrameId frame, const Eigen::Vector3d& p_W,
                                  const Eigen::Matrix3d& M, Eigen::Ref<Eigen::MatrixXd> J) const {
  const std::vector<Segment>& segs = skeleton_->segments();
  int s = skeleton_->frame(frame).segment;
  if (segs[s].dof < 0) s = segs[s].motion_parent;
  for (; s >= 0; s = segs[s].motion_parent) {
    const Segment& seg = segs[s];
    auto col = J.col(seg.dof);
    if (seg.motion == Segment::Motion::kRotation) {
      const Eigen::Vector3d w = seg.multiplier * axis_W_[s];
      col.head<3>() += w.cross(p_W - p_WS_[s]);
      col.tail<3>() += M * w;
    } else {
      col.head<3>() += seg.multiplier * axis_W_[s];
    }
  }
}

void Kinematics::AddAngularJacobian(FrameId frame, Eigen::Ref<Eigen::MatrixXd> J,
                                    double scale) const {
  const std::vector<Segment>& segs = skeleton_->segments();
  int s = skeleton_->frame(frame).segment;
  if (segs[s].dof < 0) s = segs[s].motion_parent;
  for (; s >= 0; s = segs[s].motion_parent) {
    const Segment& seg = segs[s];
    if (seg.motion == Segment::Motion::kRotation) {
      J.col(seg.dof) += (scale * seg.multiplier) * axis_W_[s];
    }
  }
}

void Kinematics::AddDirectionJacobian(FrameId frame, const Eigen::Vector3d& v_W,
                                      Eigen::Ref<Eigen::MatrixXd> J, double scale) const {
  const std::vector<Segment>& segs = skeleton_->segments();
  int s = skeleton_->frame(frame).segment;
  if (segs[s].dof < 0) s = segs[s].motion_parent;
  for (; s >= 0; s = segs[s].motion_parent) {
    const Segment& seg = segs[s];
    if (seg.motion == Segment::Motion::kRotation) {
      J.col(seg.dof) += (scale * seg.multiplier) * axis_W_[s].cross(v_W);
    }
  }
}

void Kinematics::FrameJacobian(FrameId frame, Eigen::MatrixXd* J) const {
  J->setZero(6, skeleton_->num_dofs());
  AddFrameJacobian(frame, FramePosition(frame), *J);
}

void Kinematics::PointJacobian(FrameId frame, const Eigen::Vector3d& p_F,
                               Eigen::MatrixXd* J) const {
  J->setZero(3, skeleton_->num_dofs());
  AddPointJacobian(frame, PointPosition(frame, p_F), *J);
}

void Kinematics::AngularJacobian(FrameId frame, Eigen::MatrixXd* J) const {
  J->setZero(3, skeleton_->num_dofs());
  AddAngularJacobian(frame, *J);
}

void Kinematics::ComputeMassSums() const {
  if (mass_sums_valid_) return;
  const std::vector<Segment>& segs = skeleton_->segments();
  const int n = static_cast<int>(segs.size());
  subtree_mc_.assign(n, Eigen::Vector3d::Zero());
  subtree_m_.assign(n, 0.0);
  for (int s = n - 1; s >= 0; --s) {
    if (segs[s].mass > 0.0) {
      subtree_m_[s] += segs[s].mass;
      subtree_mc_[s] += segs[s].mass * (p_WS_[s] + R_WS_[s] * segs[s].p_SC);
    }
    const int p = segs[s].parent;
    if (p >= 0) {
      subtree_m_[p] += subtree_m_[s];
      subtree_mc_[p] += subtree_mc_[s];
    }
  }
  mass_sums_valid_ = true;
}

Eigen::Vector3d Kinematics::CenterOfMass() const { return CenterOfMass(skeleton_->root_frame()); }

Eigen::Vector3d Kinematics::CenterOfMass(FrameId root) const {
  ComputeMassSums();
  const int r = skeleton_->frame(root).segment;
  if (!(subtree_m_[r] > 0.0)) return p_WS_[r];
  return subtree_mc_[r] / subtree_m_[r];
}

void Kinematics::CenterOfMassJacobian(Eigen::MatrixXd* J) const {
  CenterOfMassJacobian(skeleton_->root_frame(), J);
}

void Kinematics::CenterOfMassJacobian(FrameId root, Eigen::MatrixXd* J) const {
  ComputeMassSums();
  J->setZero(3, skeleton_->num_dofs());
  const std::vector<Segment>& segs = skeleton_->segments();
  const int r = skeleton_->frame(root).segment;
  const double M = subtree_m_[r];
  if (!(M > 0.0)) return;
  auto add = [&](int s, double m, const Eigen::Vector3d& mc) {
    const Segment& seg = segs[s];
    const double k = seg.multiplier / M;
    if (seg.motion == Segment::Motion::kRotation) {
      J->col(seg.dof) += k * axis_W_[s].cross(mc - m * p_WS_[s]);
    } else {
      J->col(seg.dof) += (k * m) * axis_W_[s];
    }
  };
  // Motions inside the subtree move their own sub-subtree's mass.
  for (int s = r; s < r + segs[r].subtree_size; ++s) {
    if (segs[s].dof >= 0 && subtree_m_[s] > 0.0) add(s, subtree_m_[s], subtree_mc_[s]);
  }
  // Motions above the subtree root move all of it.
  for (int s = segs[r].motion_parent; s >= 0; s = segs[s].motion_parent) {
    add(s, M, subtree_mc_[r]);
  }
}

}  // namespace ikopt
