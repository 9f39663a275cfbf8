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

// One side's rows of the CMU table: side "Left"/"Right", s "L"/"R", hand "lhand"/"rhand".
void AddLimbRows(std::vector<SegmentMass>* t, const std::string& side, const std::string& s,
                 const std::string& hand) {
  // Upper arm: shoulder → elbow joint centres; CM 57.72 % from the shoulder.
  t->push_back({side + "Shoulder", 0.0271, 0.5772, "upper arm"});
  // Forearm: elbow → wrist; CM 45.74 % from the elbow.
  t->push_back({side + "Elbow", 0.0162, 0.4574, "forearm"});
  // The wrist bone has zero length (lhand sits at the wrist).
  t->push_back({side + "Wrist", 0.0, 0.5, "(in hand)"});
  // Hand: wrist → 3rd metacarpale; CMU's hand bone ends at the fingers joint, which is where
  // the metacarpals end; CM 79.00 % from the wrist.
  t->push_back({hand, 0.0061, 0.79, "hand"});
  t->push_back({s + "Fingers", 0.0, 0.5, "(in hand)"});
  t->push_back({s + "Thumb", 0.0, 0.5, "(in hand)"});
  // Thigh: hip → knee joint centres; CM 40.95 % from the hip.
  t->push_back({side + "Hip", 0.1416, 0.4095, "thigh"});
  // Shank: knee → lateral malleolus (the ankle joint); CM 44.59 % from the knee.
  t->push_back({side + "Knee", 0.0433, 0.4459, "shank"});
  // Foot: de Leva measures heel → toe tip (CM 44.15 %); CMU has no heel point, so the whole foot
  // sits at the middle of the ankle → toe-joint bone (mid-foot).
  t->push_back({side + "Ankle", 0.0137, 0.5, "foot"});
  t->push_back({side + "Toe", 0.0, 0.5, "(in foot)"});
  // The clavicle belongs to de Leva's upper trunk.
  t->push_back({side + "Collar", 0.0, 0.5, "(in upper trunk)"});
}

std::vector<SegmentMass> BuildCmuTable() {
  std::vector<SegmentMass> t;
  // Trunk. CMU: Hips (pelvis centre) → LHipJoint/RHipJoint → hip joints; lowerback: Hips →
  // Chest (lumbar, 0.11 m); Chest → Chest2 (lower thorax, 0.11 m); Chest2 → lowerneck (zero) →
  // Neck (upper thorax, 0.09 m); Neck → Head → head top.
  // Lower trunk (omphalion → mid-hip, 11.17 %, CM 61.15 % of the way down, i.e. close to the hip
  // joints): split over the two pelvis bones, each at its middle, so that together they sit on
  // the mid-line between the hip joints.
  t.push_back({"Hips", 0.0, 0.5, "(pelvis: in LHipJoint/RHipJoint)"});
  t.push_back({"LHipJoint", 0.1117 / 2, 0.5, "lower trunk (half)"});
  t.push_back({"RHipJoint", 0.1117 / 2, 0.5, "lower trunk (half)"});
  // Middle trunk (xiphoid → omphalion, 16.33 %, CM 45.02 % from the xiphoid = 54.98 % from the
  // lower end of the lumbar bone).
  t.push_back({"lowerback", 0.1633, 1.0 - 0.4502, "middle trunk"});
  // Upper trunk (cervicale → xiphoid, 15.96 %, CM 50.66 % from the cervicale): it spans Chest →
  // Neck (two bones, 0.11 + 0.09 m); its CM falls at Chest2's origin, the end of the Chest bone.
  t.push_back({"Chest", 0.1596, 1.0, "upper trunk"});
  t.push_back({"Chest2", 0.0, 0.5, "(in upper trunk)"});
  t.push_back({"lowerneck", 0.0, 0.5, "(in upper trunk)"});
  // Head and neck (vertex → cervicale, 6.94 %, CM 59.76 % from the vertex = 40.24 % above the
  // cervicale). With CMU's Neck joint as the cervicale and Neck → head top (two bones of ~0.09 m)
  // as the segment, the CM is 0.8 of the way along the Neck bone.
  t.push_back({"Neck", 0.0694, 0.80, "head and neck"});
  t.push_back({"Head", 0.0, 0.5, "(in head and neck)"});
  AddLimbRows(&t, "Left", "L", "lhand");
  AddLimbRows(&t, "Right", "R", "rhand");
  return t;
}

}  // namespace

const std::vector<SegmentMass>& CmuSegmentMassTable() {
  static const std::vector<SegmentMass> table = BuildCmuTable();
  return table;
}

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
