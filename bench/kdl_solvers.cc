// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "bench/kdl_solvers.h"

#include <urdf_parser/urdf_parser.h>

#include <chrono>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/frames.hpp>
#include <limits>
#include <random>
#include <stdexcept>

namespace ikopt::bench {

const char* KdlMethodName(KdlMethod method) {
  switch (method) {
    case KdlMethod::kNrJl:
      return "kdl-nr-jl";
    case KdlMethod::kLma:
      return "kdl-lma";
    case KdlMethod::kNrJlRestarts:
      return "kdl-rr";
  }
  return "unknown";
}

std::vector<std::string> KdlSolverNames() { return {"kdl-nr-jl", "kdl-lma", "kdl-rr"}; }

bool ParseKdlMethod(const std::string& name, KdlMethod* method) {
  for (KdlMethod m : {KdlMethod::kNrJl, KdlMethod::kLma, KdlMethod::kNrJlRestarts}) {
    if (name == KdlMethodName(m)) {
      if (method) *method = m;
      return true;
    }
  }
  return false;
}

struct KdlChainModel::Impl {
  KDL::Chain chain;
  std::vector<std::string> joint_names;
  Eigen::VectorXd lower, upper;
};

namespace {

// LMA runs this many iterations per CartToJnt call, between two checks of the stop.
constexpr int kLmaIterationsPerCall = 10;

KDL::Frame ToKdl(const urdf::Pose& p) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

KDL::Frame ToKdl(const Eigen::Isometry3d& X) {
  KDL::Frame F;
  for (int r = 0; r < 3; ++r) {
    F.p(r) = X.translation()[r];
    for (int c = 0; c < 3; ++c) F.M(r, c) = X.linear()(r, c);
  }
  return F;
}

Eigen::Isometry3d FromKdl(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = F.p(r);
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
  }
  return X;
}

}  // namespace

KdlChainModel::KdlChainModel() : impl_(std::make_unique<Impl>()) {}
KdlChainModel::~KdlChainModel() = default;
KdlChainModel::KdlChainModel(KdlChainModel&&) noexcept = default;
KdlChainModel& KdlChainModel::operator=(KdlChainModel&&) noexcept = default;

const std::vector<std::string>& KdlChainModel::joint_names() const { return impl_->joint_names; }
int KdlChainModel::num_joints() const { return static_cast<int>(impl_->joint_names.size()); }
const Eigen::VectorXd& KdlChainModel::lower() const { return impl_->lower; }
const Eigen::VectorXd& KdlChainModel::upper() const { return impl_->upper; }

Eigen::Isometry3d KdlChainModel::Fk(const Eigen::VectorXd& q) const {
  KDL::ChainFkSolverPos_recursive fk(impl_->chain);
  KDL::JntArray qk(impl_->chain.getNrOfJoints());
  for (int i = 0; i < q.size() && i < static_cast<int>(qk.rows()); ++i) qk(i) = q[i];
  KDL::Frame F;
  fk.JntToCart(qk, F);
  return FromKdl(F);
}

Expected<KdlChainModel> KdlChainModel::FromUrdf(const std::string& urdf_xml,
                                                const std::string& source, const std::string& base,
                                                const std::string& tip) {
  using E = Expected<KdlChainModel>;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) return E::Error(source + ": urdfdom cannot parse the URDF (for the KDL chain)");
  urdf::LinkConstSharedPtr link = model->getLink(tip);
  if (!link) return E::Error(source + ": no link '" + tip + "' (--tip)");
  if (!model->getLink(base)) return E::Error(source + ": no link '" + base + "' (--base)");
  std::vector<urdf::JointConstSharedPtr> joints;
  while (link->name != base) {
    if (!link->parent_joint) {
      return E::Error(source + ": link '" + base + "' is not an ancestor of '" + tip + "'");
    }
    joints.push_back(link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  KdlChainModel out;
  Impl& m = *out.impl_;
  std::vector<double> lo, hi;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (auto it = joints.rbegin(); it != joints.rend(); ++it) {
    const urdf::Joint& j = **it;
    const KDL::Frame X_PJ = ToKdl(j.parent_to_joint_origin_transform);
    const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
    KDL::Joint kj(j.name, KDL::Joint::None);
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC: {
        if (j.mimic) {
          return E::Error(source + ": joint '" + j.name +
                          "' is a mimic joint; KDL chains cannot express it");
        }
        const auto type =
            j.type == urdf::Joint::PRISMATIC ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
        kj = KDL::Joint(j.name, X_PJ.p, X_PJ.M * axis, type);
        m.joint_names.push_back(j.name);
        const bool bounded = j.type != urdf::Joint::CONTINUOUS && j.limits;
        lo.push_back(bounded ? j.limits->lower : -kInf);
        hi.push_back(bounded ? j.limits->upper : kInf);
        break;
      }
      case urdf::Joint::FIXED:
        break;
      default:
        return E::Error(source + ": joint '" + j.name +
                        "' (floating/planar) cannot be part of a KDL chain");
    }
    m.chain.addSegment(KDL::Segment(j.child_link_name, kj, X_PJ));
  }
  m.lower = Eigen::Map<Eigen::VectorXd>(lo.data(), static_cast<Eigen::Index>(lo.size()));
  m.upper = Eigen::Map<Eigen::VectorXd>(hi.data(), static_cast<Eigen::Index>(hi.size()));
  return out;
}

struct KdlSolver::State {
  explicit State(const KDL::Chain& chain) : fk(chain), vel(chain) {}
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainIkSolverVel_pinv vel;
  std::unique_ptr<KDL::ChainIkSolverPos_NR_JL> nr;
  std::unique_ptr<KDL::ChainIkSolverPos_LMA> lma;
  KDL::JntArray q_min, q_max, q, q_out;
  std::mt19937_64 rng;
};

KdlSolver::KdlSolver(const KdlChainModel& model, KdlMethod method, double eps, double timeout_s,
                     std::uint64_t seed, int max_iterations)
    : model_(&model),
      method_(method),
      eps_(eps),
      timeout_s_(timeout_s),
      max_iterations_(max_iterations) {
  if (!std::isfinite(eps) || !(eps > 0.0)) throw std::invalid_argument("eps: must be > 0");
  if (!std::isfinite(timeout_s) || !(timeout_s > 0.0)) {
    throw std::invalid_argument("timeout: must be > 0");
  }
  if (max_iterations < 0) throw std::invalid_argument("max_iterations: must be >= 0");
  const KDL::Chain& chain = model.impl().chain;
  state_ = std::make_unique<State>(chain);
  const unsigned n = chain.getNrOfJoints();
  state_->q_min.resize(n);
  state_->q_max.resize(n);
  state_->q.resize(n);
  state_->q_out.resize(n);
  for (unsigned i = 0; i < n; ++i) {
    state_->q_min(i) = model.lower()[i];
    state_->q_max(i) = model.upper()[i];
  }
  state_->rng.seed(seed);
  const double kdl_eps = 0.5 * eps;
  if (method == KdlMethod::kLma) {
    Eigen::Matrix<double, 6, 1> L = Eigen::Matrix<double, 6, 1>::Ones();
    state_->lma =
        std::make_unique<KDL::ChainIkSolverPos_LMA>(chain, L, kdl_eps, kLmaIterationsPerCall);
  } else {
    state_->nr = std::make_unique<KDL::ChainIkSolverPos_NR_JL>(chain, state_->q_min, state_->q_max,
                                                               state_->fk, state_->vel, 1, kdl_eps);
  }
}

KdlSolver::~KdlSolver() = default;

Eigen::VectorXd KdlSolver::Solve(const Eigen::Isometry3d& X_BT, const Eigen::VectorXd& q_seed) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s_));
  State& s = *state_;
  const unsigned n = s.q.rows();
  for (unsigned i = 0; i < n; ++i) s.q(i) = i < q_seed.size() ? q_seed[i] : 0.0;
  const KDL::Frame target = ToKdl(X_BT);
  last_converged_ = false;
  last_restarts_ = 0;
  // The stop: the iteration budget if there is one, else the time cap.
  int iterations = 0;
  auto out_of_budget = [&](int done) {
    iterations += done;
    return max_iterations_ > 0 ? iterations >= max_iterations_ : Clock::now() >= deadline;
  };
  auto random_restart = [&] {
    for (unsigned i = 0; i < n; ++i) {
      double lo = s.q_min(i), hi = s.q_max(i);
      if (!std::isfinite(lo)) lo = -M_PI;
      if (!std::isfinite(hi)) hi = M_PI;
      const double u = static_cast<double>(s.rng() >> 11) * 0x1.0p-53;
      s.q(i) = lo + u * (hi - lo);
    }
    ++last_restarts_;
  };
  if (method_ == KdlMethod::kLma) {
    while (true) {
      const int rc = s.lma->CartToJnt(s.q, target, s.q_out);
      s.q = s.q_out;
      if (rc == KDL::SolverI::E_NOERROR) {
        last_converged_ = true;
        break;
      }
      if (rc != KDL::SolverI::E_MAX_ITERATIONS_EXCEEDED) break;  // stalled
      if (out_of_budget(kLmaIterationsPerCall)) break;
    }
  } else {
    const bool restarts = method_ == KdlMethod::kNrJlRestarts;
    double best_err = std::numeric_limits<double>::infinity();
    int since_progress = 0;
    KDL::Frame F;
    while (true) {
      // One NR_JL iteration: FK, convergence test, pinv step, clamp. Its return code is
      // E_NOERROR when the test passed at the current q (before any step).
      const int rc = s.nr->CartToJnt(s.q, target, s.q_out);
      if (rc == KDL::SolverI::E_NOERROR) {
        s.q = s.q_out;
        last_converged_ = true;
        break;
      }
      if (rc != KDL::SolverI::E_MAX_ITERATIONS_EXCEEDED) break;  // child solver failure
      const double step = (s.q_out.data - s.q.data).cwiseAbs().maxCoeff();
      s.q = s.q_out;
      if (out_of_budget(1)) break;
      if (restarts) {
        s.fk.JntToCart(s.q, F);
        const KDL::Twist d = KDL::diff(F, target);
        const double err = std::sqrt(KDL::dot(d.vel, d.vel) + KDL::dot(d.rot, d.rot));
        if (err < 0.99 * best_err) {
          best_err = err;
          since_progress = 0;
        } else {
          ++since_progress;
        }
        if (step < 1e-7 || since_progress >= 20) {
          random_restart();
          best_err = std::numeric_limits<double>::infinity();
          since_progress = 0;
        }
      }
    }
  }
  Eigen::VectorXd q(n);
  for (unsigned i = 0; i < n; ++i) q[i] = s.q(i);
  return q;
}

}  // namespace ikopt::bench
