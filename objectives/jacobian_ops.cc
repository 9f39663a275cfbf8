// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/jacobian_ops.h"

#include <cassert>
#include <vector>

namespace ikopt {

void AddProjectedPointJacobian(const Kinematics& kin, FrameId frame, const Eigen::Vector3d& p_W,
                               const Eigen::Vector3d& n_W, JacobianRowRef J_row, double scale) {
  const Skeleton& sk = kin.skeleton();
  assert(J_row.size() == sk.num_dofs());
  const std::vector<Segment>& segs = sk.segments();
  int s = sk.frame(frame).segment;
  if (segs[s].dof < 0) s = segs[s].motion_parent;
  for (; s >= 0; s = segs[s].motion_parent) {
    const Segment& seg = segs[s];
    // A rotation about (or translation along) the segment's own axis leaves that axis fixed,
    // so the world axis is R_WS · axis for both motion types.
    const Eigen::Vector3d a_W = kin.segment_rotation(s) * seg.axis;
    const double k = scale * seg.multiplier;
    if (seg.motion == Segment::Motion::kRotation) {
      J_row[seg.dof] += k * n_W.dot(a_W.cross(p_W - kin.segment_position(s)));
    } else {
      J_row[seg.dof] += k * n_W.dot(a_W);
    }
  }
}

void AddTransformedPointJacobian(const Kinematics& kin, FrameId frame, const Eigen::Vector3d& p_W,
                                 const Eigen::Matrix3d& M, Eigen::Ref<Eigen::MatrixXd> J) {
  const Skeleton& sk = kin.skeleton();
  assert(J.rows() == 3 && J.cols() == sk.num_dofs());
  const std::vector<Segment>& segs = sk.segments();
  int s = sk.frame(frame).segment;
  if (segs[s].dof < 0) s = segs[s].motion_parent;
  for (; s >= 0; s = segs[s].motion_parent) {
    const Segment& seg = segs[s];
    const Eigen::Vector3d a_W = kin.segment_rotation(s) * seg.axis;
    const Eigen::Vector3d v = seg.motion == Segment::Motion::kRotation
                                  ? Eigen::Vector3d(a_W.cross(p_W - kin.segment_position(s)))
                                  : a_W;
    J.col(seg.dof) += seg.multiplier * (M * v);
  }
}

void AddProjectedRelativeJacobian(const Kinematics& kin, FrameId frame_a,
                                  const Eigen::Vector3d& p_WA, FrameId frame_b,
                                  const Eigen::Vector3d& p_WB, const Eigen::Vector3d& n_W,
                                  JacobianRowRef J_row, double scale) {
  AddProjectedPointJacobian(kin, frame_a, p_WA, n_W, J_row, scale);
  AddProjectedPointJacobian(kin, frame_b, p_WB, n_W, J_row, -scale);
}

}  // namespace ikopt
