// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "character/figure_masses.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <unordered_map>

namespace ikopt {
namespace {

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

}  // namespace

std::vector<Eigen::Vector3d> BoneVectors(const Motion& clip) {
  std::vector<Eigen::Vector3d> bone(clip.joints.size(), Eigen::Vector3d::Zero());
  for (size_t i = 0; i < clip.joints.size(); ++i) {
    const MotionJoint& j = clip.joints[i];
    if (j.end_m && j.end_m->norm() > bone[i].norm()) bone[i] = *j.end_m;
    if (j.parent >= 0 && j.offset_m.norm() > bone[j.parent].norm()) bone[j.parent] = j.offset_m;
  }
  return bone;
}

std::vector<BoneMass> EstimateFigureMasses(const Motion& clip, const FigureMassOptions& options) {
  ValidateMotion(clip);
  if (!(std::isfinite(options.total_mass_kg) && options.total_mass_kg > 0.0)) {
    Fail("total_mass_kg: must be finite and > 0");
  }
  std::unordered_map<std::string, int> row_of;
  for (size_t r = 0; r < options.table.size(); ++r) {
    const SegmentMass& row = options.table[r];
    const std::string field = "table[" + std::to_string(r) + "]";
    if (!(row.mass_fraction >= 0.0 && row.mass_fraction <= 1.0)) {
      Fail(field + ".mass_fraction: must be in [0, 1]");
    }
    if (!(row.com_fraction >= 0.0 && row.com_fraction <= 1.0)) {
      Fail(field + ".com_fraction: must be in [0, 1]");
    }
    if (!row_of.emplace(row.joint, static_cast<int>(r)).second) {
      Fail(field + ".joint: duplicate '" + row.joint + "'");
    }
  }
  const std::vector<Eigen::Vector3d> bone = BoneVectors(clip);
  const int n = clip.num_joints();
  std::vector<BoneMass> out(n);
  double known = 0.0, unknown_length = 0.0;
  int unknown_count = 0;
  for (int i = 0; i < n; ++i) {
    const auto it = row_of.find(clip.joints[i].name);
    if (it == row_of.end()) {
      unknown_length += bone[i].norm();
      ++unknown_count;
      continue;
    }
    known += options.table[it->second].mass_fraction;
  }
  if (known > 1.0 + 1e-9) Fail("table: fractions sum to more than 1");
  // Mass left for the bones the table does not name; if every bone is named, the table rows
  // found are scaled up to the full mass (a clip missing some table bones, e.g. no fingers).
  const double leftover = unknown_count > 0 ? std::max(0.0, 1.0 - known) : 0.0;
  const double scale = unknown_count > 0 || known <= 0.0 ? 1.0 : 1.0 / known;
  const double M = options.total_mass_kg;
  for (int i = 0; i < n; ++i) {
    BoneMass& b = out[i];
    const auto it = row_of.find(clip.joints[i].name);
    if (it != row_of.end()) {
      const SegmentMass& row = options.table[it->second];
      b.source = MassSource::kTable;
      b.segment = row.segment;
      b.inertial.mass = M * row.mass_fraction * scale;
      b.inertial.p_LC = row.com_fraction * bone[i];
    } else if (unknown_length > 0.0) {
      b.source = MassSource::kLengthFallback;
      b.segment = "length fallback";
      b.inertial.mass = M * leftover * bone[i].norm() / unknown_length;
      b.inertial.p_LC = 0.5 * bone[i];
    } else {
      b.source = MassSource::kEqualFallback;
      b.segment = "equal fallback";
      b.inertial.mass = M * leftover / unknown_count;
      b.inertial.p_LC.setZero();
    }
  }
  return out;
}

FigureSkeleton MakeFigureSkeletonWithMasses(const Motion& clip, const FigureMassOptions& mass,
                                            const FigureSkeletonOptions& options) {
  ValidateMotion(clip);
  std::vector<Inertial> inertials;
  for (const BoneMass& m : EstimateFigureMasses(clip, mass)) inertials.push_back(m.inertial);
  return MakeFigureSkeleton(clip, options, inertials);
}

}  // namespace ikopt
