// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Mass estimates for motion-capture figures. A BVH file carries no masses, but balance goals
// (centre of mass over the support polygon, objectives/support_polygon_goal.h) need them. This
// file estimates one point mass per bone from a body-segment table and builds the figure
// skeleton with those masses.
//
// Bones. The bone of joint J is the segment from J's origin to the farthest of its children's
// offsets and its end point (all fixed in J's frame); a joint whose children all sit at its
// origin (CMU's Hips, Chest2, LeftWrist, ...) has a zero-length bone. A bone's mass sits at
//   p_LC = com_fraction · b_J       (in J's link frame L, m),  b_J the bone vector,
// so it moves with J's rotation, as the bone does.
//
// The table is data, not code: rows name bones (SegmentMass), and a table is read from a file
// (io/mass_table_file.h). The one shipped, data/masses/de_leva_cmu.json, maps de Leva (1996),
// "Adjustments to Zatsiorsky–Seluyanov's segment inertia parameters", J. Biomech.
// 29(9):1223–1230, Table 4 (male), onto the bone names of the CMU database's BVH conversions,
// with the reasoning of each row; `ikopt animate` uses it by default.
//
// Fallback. Bones whose name is not in the table share the mass the table leaves unassigned
// (1 − Σ fractions of the table rows found in the clip) in proportion to their length, each at its
// midpoint. A figure with no table name at all is therefore distributed entirely by bone length
// (uniform linear density); if all its bones have zero length, equally over the joints at their
// origins. The total always equals FigureMassOptions::total_mass_kg.
//
// Thread-safety: reentrant; no shared state.
#pragma once

#include <string>
#include <vector>

#include "character/figure.h"
#include "skeleton/skeleton.h"

namespace ikopt {

/// One row of a segment table: the bone of joint `joint` carries `mass_fraction` of the total
/// body mass at `com_fraction` along its bone (0 = at the joint, 1 = at the bone's end).
struct SegmentMass {
  std::string joint;          ///< joint name (matched exactly)
  double mass_fraction = 0;   ///< of the total body mass, in [0, 1]
  double com_fraction = 0.5;  ///< along the bone, in [0, 1]
  std::string segment;        ///< the table's segment name, for reports ("thigh", ...)
};


/// Options of the estimate.
struct FigureMassOptions {
  /// Total body mass, kg (> 0). 73 kg is de Leva's male reference subject. Balance goals only
  /// depend on the centre of mass, which does not depend on this number.
  double total_mass_kg = 73.0;
  /// The segment table; empty: every bone by its length (see Fallback above).
  std::vector<SegmentMass> table;
};

/// Where each estimated mass came from.
enum class MassSource { kTable, kLengthFallback, kEqualFallback };

/// The estimate for one BVH joint's bone.
struct BoneMass {
  Inertial inertial;  ///< mass (kg) and centre of mass in the joint's link frame (m)
  MassSource source = MassSource::kTable;
  std::string segment;  ///< table segment name, or "length fallback" / "equal fallback"
};

/// Bone vector b_J of each clip joint (in J's frame, m): to the farthest child OFFSET or End Site.
std::vector<Eigen::Vector3d> BoneVectors(const Motion& clip);

/// Per-joint mass estimate (index = clip joint index). Throws std::invalid_argument naming the
/// field ("total_mass_kg", "table[i].mass_fraction", "table[i].com_fraction", "table: fractions
/// sum to more than 1", "table[i].joint: duplicate") on bad options, or as ValidateMotion.
std::vector<BoneMass> EstimateFigureMasses(const Motion& clip,
                                           const FigureMassOptions& options = {});

/// MakeFigureSkeleton (character/figure.h) with the estimated masses on the links: the same links,
/// joints, DOF (names and order), frames and channel ↔ DOF map, built by the same rules documented
/// in character/figure.h, plus link inertials. Throws as MakeFigureSkeleton and
/// EstimateFigureMasses.
FigureSkeleton MakeFigureSkeletonWithMasses(const Motion& clip, const FigureMassOptions& mass = {},
                                            const FigureSkeletonOptions& options = {});

}  // namespace ikopt
