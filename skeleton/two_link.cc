// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "skeleton/two_link.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ikopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

void CheckLength(double L, const char* field) {
  if (!(std::isfinite(L) && L > 0.0)) {
    throw std::invalid_argument(std::string(field) + ": link length must be finite and > 0, got " +
                                std::to_string(L));
  }
}

// Wraps an angle to (−π, π].
double Wrap(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [−π, π]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace

const char* TwoLinkStatusName(TwoLinkStatus status) {
  switch (status) {
    case TwoLinkStatus::kTwoSolutions:
      return "two_solutions";
    case TwoLinkStatus::kOneSolution:
      return "one_solution";
    case TwoLinkStatus::kTooFar:
      return "too_far";
    case TwoLinkStatus::kTooClose:
      return "too_close";
    case TwoLinkStatus::kDegenerate:
      return "degenerate";
  }
  return "unknown";
}

Eigen::Vector2d TwoLinkForward(double L1, double L2, const TwoLinkAngles& angles) {
  CheckLength(L1, "L1");
  CheckLength(L2, "L2");
  const double a = angles.theta1, b = angles.theta1 + angles.theta2;
  return {L1 * std::cos(a) + L2 * std::cos(b), L1 * std::sin(a) + L2 * std::sin(b)};
}

TwoLinkSolution SolveTwoLink(double L1, double L2, const Eigen::Vector2d& target,
                             double relative_tolerance) {
  CheckLength(L1, "L1");
  CheckLength(L2, "L2");
  if (!target.allFinite()) throw std::invalid_argument("target: not finite");
  if (!(std::isfinite(relative_tolerance) && relative_tolerance >= 0.0)) {
    throw std::invalid_argument("relative_tolerance: must be finite and >= 0");
  }
  const double x = target.x(), y = target.y();
  const double r = std::hypot(x, y);
  const double tol = relative_tolerance * (L1 + L2);
  const double r_max = L1 + L2;
  const double r_min = std::abs(L1 - L2);
  const double heading = std::atan2(y, x);  // 0 for the origin

  TwoLinkSolution out;
  auto both = [&out](double t1, double t2) {
    out.branches[0] = {Wrap(t1), Wrap(t2)};
    out.branches[1] = out.branches[0];
  };
  if (r <= tol && r_min <= tol) {
    // Folded arm of equal links: the tip sits on the base for any θ1.
    out.status = TwoLinkStatus::kDegenerate;
    both(0.0, kPi);
    return out;
  }
  if (r > r_max + tol) {
    out.status = TwoLinkStatus::kTooFar;
    both(heading, 0.0);
    return out;
  }
  if (r < r_min - tol) {
    out.status = TwoLinkStatus::kTooClose;
    // Folded: the tip lies along link 1 if L1 > L2, opposite to it otherwise.
    both(L1 >= L2 ? heading : heading + kPi, kPi);
    return out;
  }
  // Reachable (possibly within tol of a bound: clamp the factors at zero).
  const double far = std::max(0.0, (r_max - r) * (r_max + r));   // (L1+L2)² − r²
  const double near = std::max(0.0, (r - r_min) * (r + r_min));  // r² − (L1−L2)²
  const double two_l1l2 = 2.0 * L1 * L2;
  const double c = std::clamp((r * r - L1 * L1 - L2 * L2) / two_l1l2, -1.0, 1.0);
  const double s = std::sqrt(far * near) / two_l1l2;
  // Within tol of a bound the two branches differ by at most ~sqrt(tol): report one solution,
  // but keep the computed s so that the returned angles still reach the target exactly.
  out.status = (s == 0.0 || r >= r_max - tol || r <= r_min + tol) ? TwoLinkStatus::kOneSolution
                                                                  : TwoLinkStatus::kTwoSolutions;
  for (int b = 0; b < 2; ++b) {
    const double s2 = b == 0 ? s : -s;
    const double t2 = std::atan2(s2, c);
    const double t1 = heading - std::atan2(L2 * s2, L1 + L2 * c);
    out.branches[b] = {Wrap(t1), Wrap(t2)};
  }
  return out;
}

Skeleton MakePlanarTwoLinkSkeleton(double L1, double L2) {
  CheckLength(L1, "L1");
  CheckLength(L2, "L2");
  SkeletonBuilder b("planar_two_link");
  b.AddLink("base").AddLink("link1").AddLink("link2");
  JointSpec j1;
  j1.name = "joint1";
  j1.type = JointType::kContinuous;
  j1.parent_link = "base";
  j1.child_link = "link1";
  j1.axis = Eigen::Vector3d::UnitZ();
  b.AddJoint(j1);
  JointSpec j2 = j1;
  j2.name = "joint2";
  j2.parent_link = "link1";
  j2.child_link = "link2";
  j2.X_PJ.translation() = Eigen::Vector3d(L1, 0.0, 0.0);
  b.AddJoint(j2);
  Eigen::Isometry3d X_L2T = Eigen::Isometry3d::Identity();
  X_L2T.translation() = Eigen::Vector3d(L2, 0.0, 0.0);
  b.AddFrame("tip", "link2", X_L2T);
  return b.Build();
}

}  // namespace ikopt
