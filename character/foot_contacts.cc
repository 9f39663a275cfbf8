// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "character/foot_contacts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ikopt {
namespace {

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("contacts." + field + ": " + what);
}

}  // namespace

void ContactDetectionOptions::Validate() const {
  Require(up.allFinite() && up.norm() > 1e-12, "up", "must be a finite non-zero vector");
  if (ground) Require(std::isfinite(*ground), "ground", "must be finite");
  Require(std::isfinite(height_on) && height_on >= 0.0, "height_on", "must be finite and >= 0");
  Require(std::isfinite(height_off) && height_off >= height_on, "height_off",
          "must be finite and >= height_on");
  Require(std::isfinite(speed_on) && speed_on >= 0.0, "speed_on", "must be finite and >= 0");
  Require(std::isfinite(speed_off) && speed_off >= speed_on, "speed_off",
          "must be finite and >= speed_on");
  Require(min_frames >= 1, "min_frames", "must be >= 1");
  Require(max_gap_frames >= 0, "max_gap_frames", "must be >= 0");
}

std::vector<ContactInterval> DetectContacts(const std::vector<Eigen::Vector3d>& p_W,
                                            double frame_time,
                                            const ContactDetectionOptions& options) {
  options.Validate();
  if (!(std::isfinite(frame_time) && frame_time > 0.0)) {
    throw std::invalid_argument("frame_time: must be finite and > 0");
  }
  const int n = static_cast<int>(p_W.size());
  std::vector<ContactInterval> out;
  if (n == 0) return out;
  for (const Eigen::Vector3d& p : p_W) {
    if (!p.allFinite()) throw std::invalid_argument("p_W: a position is not finite");
  }
  const Eigen::Vector3d up = options.up.normalized();
  double ground = std::numeric_limits<double>::infinity();
  if (options.ground) {
    ground = *options.ground;
  } else {
    for (const Eigen::Vector3d& p : p_W) ground = std::min(ground, up.dot(p));
  }
  auto speed = [&](int t) {
    if (n == 1) return 0.0;
    const int a = std::max(0, t - 1), b = std::min(n - 1, t + 1);
    return (p_W[b] - p_W[a]).norm() / ((b - a) * frame_time);
  };
  // Hysteresis.
  bool in = false;
  for (int t = 0; t < n; ++t) {
    const double h = up.dot(p_W[t]) - ground;
    const double v = speed(t);
    if (!in && h <= options.height_on && v <= options.speed_on) {
      in = true;
      out.push_back({t, t});
    } else if (in && (h > options.height_off || v > options.speed_off)) {
      in = false;
    }
    if (in) out.back().last = t;
  }
  // Close short gaps.
  std::vector<ContactInterval> merged;
  for (const ContactInterval& c : out) {
    if (!merged.empty() && c.first - merged.back().last - 1 <= options.max_gap_frames) {
      merged.back().last = c.last;
    } else {
      merged.push_back(c);
    }
  }
  // Drop short contacts.
  std::vector<ContactInterval> kept;
  for (const ContactInterval& c : merged) {
    if (c.num_frames() >= options.min_frames) kept.push_back(c);
  }
  return kept;
}

double ContactSlide(const std::vector<Eigen::Vector3d>& p_W, const ContactInterval& contact) {
  if (contact.first < 0 || contact.last < contact.first ||
      contact.last >= static_cast<int>(p_W.size())) {
    throw std::invalid_argument("contact: interval outside the trajectory");
  }
  double slide = 0.0;
  for (int t = contact.first; t <= contact.last; ++t) {
    slide = std::max(slide, (p_W[t] - p_W[contact.first]).norm());
  }
  return slide;
}

double Smoothstep(double s) {
  s = std::min(1.0, std::max(0.0, s));
  return s * s * (3.0 - 2.0 * s);
}

ContactTimeline MakeContactTimeline(const std::vector<ContactInterval>& contacts, int num_frames,
                                    int release_frames) {
  ContactTimeline tl;
  tl.contact_at.assign(num_frames, -1);
  tl.release_of.assign(num_frames, -1);
  tl.release_s.assign(num_frames, 0.0);
  for (size_t k = 0; k < contacts.size(); ++k) {
    const ContactInterval& ci = contacts[k];
    for (int t = std::max(0, ci.first); t <= std::min(num_frames - 1, ci.last); ++t) {
      tl.contact_at[t] = static_cast<int>(k);
    }
    for (int t = ci.last + 1; t <= std::min(num_frames - 1, ci.last + release_frames); ++t) {
      if (tl.contact_at[t] >= 0) break;
      tl.release_of[t] = static_cast<int>(k);
      tl.release_s[t] = Smoothstep(static_cast<double>(t - ci.last) / (release_frames + 1));
    }
  }
  return tl;
}

}  // namespace ikopt
