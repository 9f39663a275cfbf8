// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Foot-contact detection on a motion clip: the frames during which a point of the figure (a toe,
// an ankle, a heel marker) rests on the ground. `ikopt animate` locks such a point where it was
// when the contact began (character/motion_edit.h).
//
// Per frame t of a point trajectory p_W(t) (m, world frame), with û the unit up axis:
//   height h(t) = û·p_W(t) − g, where g is the ground height (m along û): given, or (default) the
//            lowest û·p_W over the clip, so each point is measured from its own lowest position
//            (a toe joint sits a few cm above the floor, its End Site at it).
//   speed  v(t) = |p_W(t+1) − p_W(t−1)| / (2Δt) (m/s; one-sided differences at the ends).
// Hysteresis: a contact starts at the first frame with h ≤ height_on and v ≤ speed_on, and lasts
// while h ≤ height_off and v ≤ speed_off (height_off ≥ height_on, speed_off ≥ speed_on), so a
// point hovering at a threshold does not chatter in and out. Then gaps of at most
// max_gap_frames frames between two contacts are closed, and contacts shorter than min_frames
// frames are dropped.
//
// Slide of a contact [a, b] (a metric for reports and tests): max over t ∈ [a, b] of
// |p_W(t) − p_W(a)| (m): how far the point wanders from where the contact began.
//
// Thread-safety: pure functions.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace ikopt {

/// Thresholds of the detector (see the file comment). SI units.
struct ContactDetectionOptions {
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();  ///< û (BVH files are y-up); normalised
  std::optional<double> ground;  ///< g (m along û); nullopt: the point's lowest height
  double height_on = 0.03;       ///< m above g to enter a contact
  double height_off = 0.05;      ///< m above g to leave it
  double speed_on = 0.3;         ///< m/s to enter a contact
  double speed_off = 0.6;        ///< m/s to leave it
  int min_frames = 6;            ///< shortest contact kept (frames)
  int max_gap_frames = 2;        ///< gaps this short between contacts are closed (frames)

  /// Throws std::invalid_argument naming the field ("contacts.height_off", ...) if a value is
  /// not finite, a threshold negative, height_off < height_on, speed_off < speed_on,
  /// min_frames < 1, max_gap_frames < 0 or up of zero length.
  void Validate() const;
};

/// A contact: frames [first, last], inclusive.
struct ContactInterval {
  int first = 0;
  int last = 0;
  int num_frames() const { return last - first + 1; }
  bool contains(int t) const { return first <= t && t <= last; }
  friend bool operator==(const ContactInterval& a, const ContactInterval& b) {
    return a.first == b.first && a.last == b.last;
  }
};

/// Contacts of one point trajectory (one position per frame, frame_time s apart), ascending and
/// disjoint. Throws std::invalid_argument if the options are invalid, frame_time is not > 0 or a
/// position is not finite. An empty trajectory has no contacts.
std::vector<ContactInterval> DetectContacts(const std::vector<Eigen::Vector3d>& p_W,
                                            double frame_time,
                                            const ContactDetectionOptions& options = {});

/// Smoothstep s² (3 − 2s) of s clamped to [0, 1]: the blend of locks, releases and ramps.
double Smoothstep(double s);

/// Per frame of a clip of `num_frames` frames: the contact it lies in (contact_at, an index into
/// `contacts`, or −1) and, in the `release_frames` frames after a contact (until the next one),
/// the contact being released (release_of, or −1) with its blend weight release_s =
/// Smoothstep((t − last) / (release_frames + 1)) (0 elsewhere).
struct ContactTimeline {
  std::vector<int> contact_at, release_of;
  std::vector<double> release_s;
};
ContactTimeline MakeContactTimeline(const std::vector<ContactInterval>& contacts, int num_frames,
                                    int release_frames);

/// The slide of a contact (see the file comment), m. Throws std::invalid_argument if the
/// interval is outside the trajectory.
double ContactSlide(const std::vector<Eigen::Vector3d>& p_W, const ContactInterval& contact);

}  // namespace ikopt
