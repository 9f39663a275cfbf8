// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "chain_ik.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "solver/batch.h"
#include "solver/solver_names.h"

namespace ikopt::python {

namespace {

const ChainIkOptions& Checked(const ChainIkOptions& options) {
  if (!std::isfinite(options.eps) || !(options.eps > 0.0)) {
    throw std::invalid_argument("eps: must be > 0");
  }
  if (options.max_restarts < 0 &&
      (!std::isfinite(options.timeout_s) || !(options.timeout_s > 0.0))) {
    throw std::invalid_argument("timeout: must be > 0");
  }
  const std::vector<std::string> names = SolverNames();
  if (std::find(names.begin(), names.end(), options.solver) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("solver: unknown solver '" + options.solver + "' (known: " + list +
                                ")");
  }
  return options;
}

}  // namespace

ChainIk::ChainIk(std::shared_ptr<const Skeleton> skeleton, const std::string& base,
                 const std::string& tip, const ChainIkOptions& options)
    : options_(Checked(options)),
      chain_(skeleton, skeleton->GetFrame(base, "base"), skeleton->GetFrame(tip, "tip")) {}

ChainIk::Workspace::Workspace(const ChainIk& ik)
    : solver(MakeSolver(ik.options_.solver)),
      problem(ik.chain_.MakeProblem(Eigen::Isometry3d::Identity())),
      kin(ik.chain_.skeleton()),
      q_seed(ik.chain_.q_mid()),
      q_chain(ik.chain_.num_dofs()) {
  // The error check reads the tip only: FK of its ancestors alone (the same arithmetic).
  kin.SetActiveFrames({ik.chain_.tip()});
}

std::unique_ptr<ChainIk::Workspace> ChainIk::Acquire() const {
  {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (!pool_.empty()) {
      std::unique_ptr<Workspace> ws = std::move(pool_.back());
      pool_.pop_back();
      return ws;
    }
  }
  return std::make_unique<Workspace>(*this);
}

void ChainIk::Release(std::unique_ptr<Workspace> ws) const {
  std::lock_guard<std::mutex> lock(pool_mutex_);
  pool_.push_back(std::move(ws));
}

std::vector<std::string> ChainIk::joint_names() const {
  std::vector<std::string> names;
  for (int i : dofs()) names.push_back(skeleton().dof_name(i));
  return names;
}

Eigen::VectorXd ChainIk::lower() const { return chain_.ChainValues(skeleton().lower_limits()); }
Eigen::VectorXd ChainIk::upper() const { return chain_.ChainValues(skeleton().upper_limits()); }
Eigen::VectorXd ChainIk::mid_seed() const { return chain_.ChainValues(chain_.q_mid()); }

SolverOptions ChainIk::MakeSolverOptions(std::uint64_t random_seed) const {
  return ChainSolverOptions(options_.eps, options_.timeout_s, options_.max_restarts, random_seed);
}

Eigen::Isometry3d ChainIk::TipPose(const Eigen::VectorXd& q_chain) const {
  Kinematics kin(skeleton());
  return chain_.TipPose(q_chain, &kin);
}

SolveResult ChainIk::SolveIn(Workspace* ws, const Eigen::Isometry3d& X_BT, const double* seed_chain,
                             std::uint64_t random_seed, double* position_error,
                             double* rotation_error) const {
  const std::vector<int>& d = dofs();
  if (seed_chain) {
    for (size_t k = 0; k < d.size(); ++k) ws->q_seed[d[k]] = seed_chain[k];
  } else {
    for (int i : d) ws->q_seed[i] = chain_.q_mid()[i];
  }
  ws->problem.set_seed(ws->q_seed);
  chain_.SetTarget(X_BT, &ws->problem);
  SolveResult result = ws->solver->Solve(ws->problem, MakeSolverOptions(random_seed));
  for (size_t k = 0; k < d.size(); ++k) ws->q_chain[k] = result.q[d[k]];
  const ChainErrors e = chain_.Errors(ws->q_chain, X_BT, &ws->kin);
  *position_error = e.position;
  *rotation_error = e.rotation;
  return result;
}

ChainSolve ChainIk::Solve(const Eigen::Isometry3d& X_BT, const Eigen::VectorXd* seed_chain,
                          std::uint64_t random_seed) const {
  std::unique_ptr<Workspace> ws = Acquire();
  ChainSolve out;
  out.result = SolveIn(ws.get(), X_BT, seed_chain ? seed_chain->data() : nullptr, random_seed,
                       &out.position_error, &out.rotation_error);
  out.q_chain = ws->q_chain;
  Release(std::move(ws));
  return out;
}

void ChainIk::SolveMany(const std::vector<Eigen::Isometry3d>& targets, const double* seeds,
                        const Eigen::VectorXd* seed, int threads, std::uint64_t random_seed,
                        const ChainBatchOut& out) const {
  const int N = static_cast<int>(targets.size());
  const int n = num_dofs();
  std::vector<std::unique_ptr<Workspace>> workspaces(BatchThreads(N, threads));
  RunBatch(N, threads, [&](int w, int i) {
    if (!workspaces[w]) workspaces[w] = Acquire();
    Workspace* ws = workspaces[w].get();
    const double* s =
        seeds ? seeds + static_cast<std::ptrdiff_t>(i) * n : (seed ? seed->data() : nullptr);
    SolveResult r;
    try {
      r = SolveIn(ws, targets[i], s, random_seed + static_cast<std::uint64_t>(i),
                  &out.position_error[i], &out.rotation_error[i]);
    } catch (const std::exception&) {
      // Only the tip goal's own checks can throw (a target the caller's checks let through
      // within rounding); nothing may leave a worker thread: report the item as invalid.
      r.status = SolveStatus::kInvalidInput;
      ws->q_chain = chain_.ChainValues(ws->q_seed);
      out.position_error[i] = out.rotation_error[i] = std::numeric_limits<double>::quiet_NaN();
    }
    std::copy(ws->q_chain.data(), ws->q_chain.data() + n,
              out.q + static_cast<std::ptrdiff_t>(i) * n);
    out.time_s[i] = r.time_s;
    out.converged[i] = r.converged();
    out.iterations[i] = r.iterations;
    out.restarts[i] = r.restarts;
    out.status[i] = r.status;
  });
  for (std::unique_ptr<Workspace>& ws : workspaces) {
    if (ws) Release(std::move(ws));
  }
}

}  // namespace ikopt::python
