# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""ikopt: inverse kinematics as nonlinear programming (Zhao & Badler 1994), from Python.

Goals are residual terms with analytic Jacobians on an immutable Skeleton; a Problem holds
weighted goals, joint bounds and linear constraints; ikopt.solve runs a solver (projected
Levenberg-Marquardt by default; Ceres, NLopt and Jacobian baselines by name). ChainIK is a
tracikpy-like front end for one chain. Units: metres and radians; poses are 4x4 numpy arrays.
Batches (ChainIK.solve_many, solve_batch) run on C++ threads without the GIL.

See docs/python.md of the project for a tour.
"""

from ._ikopt import (  # noqa: F401  (the public API, re-exported)
    __version__,
    CMU_LENGTH_SCALE,
    AimGoal,
    BandedGoal,
    ChainBatchResult,
    ChainIK,
    ChainSolveResult,
    CollisionGoal,
    CollisionObstacle,
    CollisionSetup,
    DirectionGoal,
    DistanceGoal,
    GradientCheckResult,
    HalfSpaceGoal,
    JointBounds,
    JointLimitAvoidanceGoal,
    LinearConstraints,
    LineGoal,
    Motion,
    Objective,
    OrientationGoal,
    PlaneGoal,
    PoseGoal,
    PositionGoal,
    PostureGoal,
    Problem,
    PythonGoal,
    RetargetResult,
    Skeleton,
    SmoothnessGoal,
    SolveResult,
    SolverOptions,
    SupportPolygonGoal,
    TermReport,
    VectorPairOrientationGoal,
    check_jacobian,
    load_bvh,
    load_collision,
    load_goal_file,
    load_pose_file,
    parse_goal_file,
    pose_json,
    retarget,
    solve,
    solve_batch,
    solver_names,
)

from ._ikopt import _skeleton_from_bvh


def _from_bvh(path, length_scale=1.0):
    """The Skeleton of a BVH clip (see load_bvh): the root floating below a fixed 'world' link,
    every joint its channels, end sites as frames '<joint>_end'. length_scale: metres per file
    unit (ikopt.CMU_LENGTH_SCALE for the CMU database). Raises ValueError naming file and line."""
    return _skeleton_from_bvh(path, length_scale)


Skeleton.from_bvh = staticmethod(_from_bvh)


# tracikpy-style conveniences on ChainIK (IKSolver.ik, .joint_limits, .number_of_joints).
def _chain_ik(self, ee_pose, qinit=None):
    """tracikpy's IKSolver.ik: the chain values reaching ee_pose (4x4, base frame) from qinit
    (default mid-limits), or None if no solution was found."""
    res = self.solve(ee_pose, seed=qinit)
    return res.q if res.converged else None


ChainIK.ik = _chain_ik
ChainIK.joint_limits = property(lambda self: (self.lower, self.upper),
                                doc="(lower, upper) chain limits, rad or m (tracikpy's name).")
ChainIK.number_of_joints = property(lambda self: self.num_joints,
                                    doc="Chain DOF (tracikpy's name).")

__all__ = [name for name in dir() if not name.startswith("_")]
