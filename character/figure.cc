// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "character/figure.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <stdexcept>

namespace ikopt {
namespace {

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

}  // namespace

FigureSkeleton MakeFigureSkeleton(const Motion& clip, const FigureSkeletonOptions& options) {
  return MakeFigureSkeleton(clip, options, {});
}

FigureSkeleton MakeFigureSkeleton(const Motion& clip, const FigureSkeletonOptions& options,
                                  const std::vector<Inertial>& link_inertials) {
  ValidateMotion(clip);
  if (!link_inertials.empty() && static_cast<int>(link_inertials.size()) != clip.num_joints()) {
    Fail("link_inertials: " + std::to_string(link_inertials.size()) + " entries for " +
         std::to_string(clip.num_joints()) + " joints");
  }
  if (options.world_link.empty()) Fail("world_link: empty name");
  if (clip.FindJoint(options.world_link)) {
    Fail("world_link: '" + options.world_link + "' is also a BVH joint name");
  }
  SkeletonBuilder builder("bvh");
  builder.AddLink(options.world_link);
  for (int i = 0; i < clip.num_joints(); ++i) {
    builder.AddLink(clip.joints[i].name, link_inertials.empty() ? Inertial{} : link_inertials[i]);
  }
  for (const MotionJoint& j : clip.joints) {
    JointSpec js;
    js.name = j.name;
    js.parent_link = j.parent < 0 ? options.world_link : clip.joints[j.parent].name;
    js.child_link = j.name;
    js.X_PJ = Eigen::Isometry3d::Identity();
    js.X_PJ.translation() = j.offset_m;
    // Positions act along the parent's axes wherever they are listed: put them first.
    std::vector<MotionChannel> order = j.channels;
    std::stable_partition(order.begin(), order.end(), IsPositionChannel);
    int positions = 0;
    for (MotionChannel c : order) {
      Channel ch;
      ch.translation = IsPositionChannel(c);
      positions += ch.translation;
      ch.axis = Eigen::Vector3d::Unit(MotionChannelAxis(c));
      ch.suffix = MotionChannelName(c);
      js.channels.push_back(ch);
    }
    const int n = static_cast<int>(order.size());
    if (n == 0) {
      js.type = JointType::kFixed;
    } else if (n == 3 && positions == 0) {
      js.type = JointType::kBall;
    } else if (n == 6 && positions == 3) {
      js.type = JointType::kFloating;
    } else {
      js.type = JointType::kChannels;
    }
    builder.AddJoint(js);
    if (j.end_m) {
      Eigen::Isometry3d X_LE = Eigen::Isometry3d::Identity();
      X_LE.translation() = *j.end_m;
      builder.AddFrame(j.name + options.end_suffix, j.name, X_LE);
    }
  }
  FigureSkeleton out;
  auto sk = std::make_shared<Skeleton>(builder.Build());
  const int nc = clip.num_channels();
  out.dof_of_channel.assign(nc, -1);
  out.channel_of_dof.assign(sk->num_dofs(), -1);
  for (const MotionJoint& j : clip.joints) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      const int c = j.first_channel + static_cast<int>(k);
      const int dof = sk->GetDof(j.name + "_" + MotionChannelName(j.channels[k]));
      out.dof_of_channel[c] = dof;
      out.channel_of_dof[dof] = c;
    }
  }
  if (nc != sk->num_dofs()) Fail("bvh skeleton: channel and DOF counts differ");  // invariant
  out.skeleton = std::move(sk);
  return out;
}

Eigen::VectorXd FigureSkeleton::FrameConfiguration(const Motion& clip, int frame) const {
  if (clip.values.cols() != static_cast<Eigen::Index>(dof_of_channel.size())) {
    Fail("clip: " + std::to_string(clip.values.cols()) + " channels, skeleton expects " +
         std::to_string(dof_of_channel.size()));
  }
  if (frame < 0 || frame >= clip.num_frames()) {
    Fail("frame: " + std::to_string(frame) + " out of range [0, " +
         std::to_string(clip.num_frames()) + ")");
  }
  Eigen::VectorXd q(dof_of_channel.size());
  for (size_t c = 0; c < dof_of_channel.size(); ++c) q[dof_of_channel[c]] = clip.values(frame, c);
  return q;
}

void FigureSkeleton::SetFrameConfiguration(const Eigen::VectorXd& q, int frame,
                                           Motion* clip) const {
  if (clip == nullptr) Fail("clip: null");
  if (clip->values.cols() != static_cast<Eigen::Index>(dof_of_channel.size())) {
    Fail("clip: " + std::to_string(clip->values.cols()) + " channels, skeleton expects " +
         std::to_string(dof_of_channel.size()));
  }
  if (q.size() != static_cast<Eigen::Index>(channel_of_dof.size())) {
    Fail("q: size " + std::to_string(q.size()) + ", expected " +
         std::to_string(channel_of_dof.size()));
  }
  if (frame < 0 || frame >= clip->num_frames()) {
    Fail("frame: " + std::to_string(frame) + " out of range [0, " +
         std::to_string(clip->num_frames()) + ")");
  }
  for (size_t c = 0; c < dof_of_channel.size(); ++c) clip->values(frame, c) = q[dof_of_channel[c]];
}

}  // namespace ikopt
