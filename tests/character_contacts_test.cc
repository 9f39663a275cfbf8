// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Foot-contact detection (character/foot_contacts.h) on synthetic trajectories with known contacts.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "character/foot_contacts.h"

namespace ikopt {
namespace {

constexpr double kDt = 0.01;  // 100 Hz

// A point that walks along z: planted (y = 0.02, still) on [0, 29], [60, 99], [130, 159];
// swinging (lifted up to 0.2 m while moving 0.6 m forward) in between.
std::vector<Eigen::Vector3d> Steps() {
  std::vector<Eigen::Vector3d> p;
  double z = 0.0;
  auto swing = [&](int frames) {
    const double z0 = z;
    for (int k = 1; k <= frames; ++k) {
      const double s = static_cast<double>(k) / frames;
      z = z0 + 0.6 * s;
      p.emplace_back(0.1, 0.02 + 0.2 * std::sin(M_PI * s), z);
    }
  };
  auto plant = [&](int frames) {
    for (int k = 0; k < frames; ++k) p.emplace_back(0.1, 0.02, z);
  };
  plant(30);
  swing(30);
  plant(40);
  swing(30);
  plant(30);
  return p;
}

TEST(FootContacts, FindsThePlantedPhases) {
  const std::vector<Eigen::Vector3d> p = Steps();
  const std::vector<ContactInterval> c = DetectContacts(p, kDt);
  ASSERT_EQ(c.size(), 3u);
  // Each contact covers its planted phase, give or take the frames where the speed estimate
  // (central difference) and the lift are still below the thresholds.
  EXPECT_EQ(c[0].first, 0);
  EXPECT_NEAR(c[0].last, 29, 3);
  EXPECT_NEAR(c[1].first, 60, 3);
  EXPECT_NEAR(c[1].last, 99, 3);
  EXPECT_NEAR(c[2].first, 130, 3);
  EXPECT_EQ(c[2].last, 159);
  for (const ContactInterval& ci : c) EXPECT_LT(ContactSlide(p, ci), 0.02);
}

TEST(FootContacts, HysteresisKeepsAHoveringPointInContact) {
  // Height alternating around height_on (0.03 + ground) but below height_off: one contact.
  std::vector<Eigen::Vector3d> p;
  for (int t = 0; t < 50; ++t) p.emplace_back(0, (t % 2) ? 0.035 : 0.025, 0);
  p.front().y() = 0.0;  // the ground (lowest point) at 0
  ContactDetectionOptions opt;
  opt.speed_on = opt.speed_off = 1e9;  // height only
  opt.height_on = 0.03;
  opt.height_off = 0.05;
  const std::vector<ContactInterval> c = DetectContacts(p, kDt, opt);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].first, 0);
  EXPECT_EQ(c[0].last, 49);
  // Without hysteresis (off == on) the same point chatters: contacts of one or two frames, all
  // shorter than min_frames, are dropped.
  opt.height_off = 0.03;
  opt.max_gap_frames = 0;
  EXPECT_TRUE(DetectContacts(p, kDt, opt).empty());
  // ... unless the gaps are closed.
  opt.max_gap_frames = 1;
  EXPECT_EQ(DetectContacts(p, kDt, opt).size(), 1u);
}

TEST(FootContacts, ShortContactsAreDropped) {
  std::vector<Eigen::Vector3d> p;
  for (int t = 0; t < 20; ++t) p.emplace_back(0, t >= 5 && t < 9 ? 0.0 : 0.3, 0);
  ContactDetectionOptions opt;
  opt.speed_on = opt.speed_off = 1e9;  // height only
  opt.min_frames = 4;
  ASSERT_EQ(DetectContacts(p, kDt, opt).size(), 1u);
  EXPECT_EQ(DetectContacts(p, kDt, opt)[0], (ContactInterval{5, 8}));
  opt.min_frames = 5;
  EXPECT_TRUE(DetectContacts(p, kDt, opt).empty());
}

TEST(FootContacts, GivenGroundAndUpAxis) {
  // z-up data: the point rests at z = 1.0 (a platform); with the ground at 0 it never touches.
  std::vector<Eigen::Vector3d> p(30, Eigen::Vector3d(0, 0, 1.0));
  ContactDetectionOptions opt;
  opt.up = Eigen::Vector3d::UnitZ();
  EXPECT_EQ(DetectContacts(p, kDt, opt).size(), 1u);  // ground = its lowest height
  opt.ground = 0.0;
  EXPECT_TRUE(DetectContacts(p, kDt, opt).empty());
  opt.ground = 0.99;
  EXPECT_EQ(DetectContacts(p, kDt, opt).size(), 1u);
}

TEST(FootContacts, SlideIsTheLargestDistanceFromTheContactStart) {
  std::vector<Eigen::Vector3d> p;
  for (int t = 0; t < 10; ++t) p.emplace_back(0.001 * t, 0, 0);
  EXPECT_NEAR(ContactSlide(p, {2, 7}), 0.005, 1e-15);
  EXPECT_THROW((void)ContactSlide(p, {5, 12}), std::invalid_argument);
}

TEST(FootContacts, BadOptionsNameTheField) {
  const std::vector<Eigen::Vector3d> p(5, Eigen::Vector3d::Zero());
  auto message = [&](const ContactDetectionOptions& o) {
    try {
      (void)DetectContacts(p, kDt, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ContactDetectionOptions o;
  o.height_off = 0.01;  // below height_on
  EXPECT_NE(message(o).find("contacts.height_off"), std::string::npos);
  o = {};
  o.speed_on = -1;
  EXPECT_NE(message(o).find("contacts.speed_on"), std::string::npos);
  o = {};
  o.min_frames = 0;
  EXPECT_NE(message(o).find("contacts.min_frames"), std::string::npos);
  o = {};
  o.up = Eigen::Vector3d::Zero();
  EXPECT_NE(message(o).find("contacts.up"), std::string::npos);
  EXPECT_THROW((void)DetectContacts(p, 0.0), std::invalid_argument);
  EXPECT_TRUE(DetectContacts({}, kDt).empty());
}

}  // namespace
}  // namespace ikopt
