// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Typed indices for frames and joints: names are resolved once (Skeleton::GetFrame/GetJoint)
// and the hot paths use these ids.
#pragma once

namespace ikopt {

/// Index of a frame (link frame or user frame) of a Skeleton.
struct FrameId {
  int value = -1;
  bool valid() const { return value >= 0; }
  friend bool operator==(FrameId a, FrameId b) { return a.value == b.value; }
  friend bool operator!=(FrameId a, FrameId b) { return a.value != b.value; }
};

/// Index of a joint of a Skeleton.
struct JointId {
  int value = -1;
  bool valid() const { return value >= 0; }
  friend bool operator==(JointId a, JointId b) { return a.value == b.value; }
  friend bool operator!=(JointId a, JointId b) { return a.value != b.value; }
};

}  // namespace ikopt
