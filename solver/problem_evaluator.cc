// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/problem_evaluator.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace ikopt {
namespace {

// v->assign(n, x) without std::vector's out-of-line assign: resized only when the size
// differs (keeping the storage), then filled inline.
template <typename T>
void Fill(std::vector<T>* v, size_t n, const T& x) {
  if (v->size() != n) v->resize(n);
  std::fill(v->begin(), v->end(), x);
}
template <typename T>
void Resize(std::vector<T>* v, size_t n) {
  if (v->size() != n) v->resize(n);
}

// out(:, a) = w · full(:, free[a]) for the `rows` rows of a term, a = 0 … k−1 (columns of
// leading dimensions ld_full and ld), each entry of full set to 0 once read (the free columns
// of J_full_ are zero between evaluations, so the next one needs no clearing pass over them);
// false if an entry is not finite. Two running sums of the entries times 0 carry the test
// (they stay 0 unless an entry is NaN or ∞), one per SSE2 lane. A template on the row count
// for the pose goal's 6 and a point goal's 3: with a run-time count the copy cost ~375
// instructions per Panda evaluation (callgrind).
template <int R>
bool MoveFreeColumnsN(int rows_rt, double* full, Eigen::Index ld_full, const int* free, int k,
                      double w, double* out, Eigen::Index ld) {
  const int rows = R > 0 ? R : rows_rt;
  double zero0 = 0.0, zero1 = 0.0;
  for (int a = 0; a < k; ++a) {
    double* from = full + free[a] * ld_full;
    double* to = out + a * ld;
    int i = 0;
    for (; i + 2 <= rows; i += 2) {
      const double v0 = w * from[i], v1 = w * from[i + 1];
      from[i] = 0.0;
      from[i + 1] = 0.0;
      to[i] = v0;
      to[i + 1] = v1;
      zero0 += v0 * 0.0;
      zero1 += v1 * 0.0;
    }
    if (i < rows) {
      to[i] = w * from[i];
      from[i] = 0.0;
      zero0 += to[i] * 0.0;
    }
  }
  return zero0 + zero1 == 0.0;
}
bool MoveFreeColumns(int rows, double* full, Eigen::Index ld_full, const int* free, int k,
                     double w, double* out, Eigen::Index ld) {
  switch (rows) {
    case 3: return MoveFreeColumnsN<3>(rows, full, ld_full, free, k, w, out, ld);
    case 6: return MoveFreeColumnsN<6>(rows, full, ld_full, free, k, w, out, ld);
    default: return MoveFreeColumnsN<0>(rows, full, ld_full, free, k, w, out, ld);
  }
}

// full(:, cols[a]) = 0 for the `rows` rows of a term, a = 0 … k−1; inline, by the row counts
// of MoveFreeColumns (std::fill_n of a run-time count calls memset once per column).
template <int R>
void ClearColumnsN(int rows_rt, double* full, Eigen::Index ld_full, const int* cols, int k) {
  const int rows = R > 0 ? R : rows_rt;
  for (int a = 0; a < k; ++a) {
    double* to = full + cols[a] * ld_full;
    for (int i = 0; i < rows; ++i) to[i] = 0.0;
  }
}
void ClearColumns(int rows, double* full, Eigen::Index ld_full, const int* cols, int k) {
  switch (rows) {
    case 3: return ClearColumnsN<3>(rows, full, ld_full, cols, k);
    case 6: return ClearColumnsN<6>(rows, full, ld_full, cols, k);
    default: return ClearColumnsN<0>(rows, full, ld_full, cols, k);
  }
}

// to[0, n) = from[0, n), with fixed-size forms for a point's 3 rows and a pose's 6 (an
// evaluation with J of an arm copies one pose: Eigen's segment assignment of a run-time size
// cost ~33 instructions, ~1 % of a UR5e solve; callgrind).
template <int N>
void CopyRowsN(const double* from, double* to) {
  for (int i = 0; i < N; ++i) to[i] = from[i];
}
void CopyRows(int n, const double* from, double* to) {
  switch (n) {
    case 3: return CopyRowsN<3>(from, to);
    case 6: return CopyRowsN<6>(from, to);
    default:
      for (int i = 0; i < n; ++i) to[i] = from[i];
  }
}

// True if every entry is finite: each entry times zero is ±0 when it is finite and NaN when it
// is infinite or NaN, so their sum is finite exactly then. One vectorised reduction, where
// Eigen's allFinite tests the entries one by one with a branch each (callgrind: ~400
// instructions for a 13 × 7 Jacobian, a tenth of an arm's evaluation).
template <typename Derived>
bool AllFinite(const Eigen::DenseBase<Derived>& a) {
  return std::isfinite((a.derived().array() * 0.0).sum());
}

}  // namespace

ProblemEvaluator::ProblemEvaluator(const Problem& problem, const SolverOptions& options)
    : skeleton_(problem.skeleton_ptr()),
      problem_(&problem),
      options_(&options),
      kin_(problem.skeleton()) {
  Compile();
}

void ProblemEvaluator::Reset(const Problem& problem, const SolverOptions& options) {
  assert(CanReset(problem));
  problem_ = &problem;
  options_ = &options;
  kin_valid_ = false;
  Compile();
}

void ProblemEvaluator::UpdateKinematics(const Eigen::Ref<const Eigen::VectorXd>& q) {
  // A θ equal bit for bit to the last one gives the same poses (the pass is deterministic);
  // bits, not ==, so that −0 and +0 (and NaN) are told apart as the pass would.
  if (kin_valid_ && SameBits(kin_.q(), q)) return;
  kin_.Update(q);
  kin_valid_ = true;
  plain_levels_ = 0;
}

void ProblemEvaluator::Compile() {
  // The empty state (an evaluator whose compile stops at an error is left in it); clear() and
  // Fill() keep the storage of an earlier problem. free_ is cleared only by an error found
  // before the free set is made (fail), so that a good problem resizes it in place.
  error_.clear();
  all_free_ = true;
  m_ = 0;
  m_hard_ = 0;
  soft_.clear();
  hard_.clear();
  plain_with_jacobian_ = true;
  Fill(&level_number_, 1, 0);
  Fill(&level_begin_, 2, 0);
  Fill(&level_goals_, 1, char{0});
  plain_levels_ = 0;
  active_levels_ = 1;
  evaluations_ = 0;
  const Problem& problem = *problem_;
  const SolverOptions& options = *options_;
  const Skeleton& sk = problem.skeleton();
  const int n = sk.num_dofs();
  const JointBounds& b = problem.bounds();
  // term_level_ is emptied only here, not above: a good problem refills it in place (growing
  // it again from empty was an out-of-line call, ~70 instructions a solve).
  auto fail = [this](std::string why) {
    free_.clear();
    term_level_.clear();
    error_ = std::move(why);
  };
  if (problem.seed().size() != n) {
    return fail("seed: has " + std::to_string(problem.seed().size()) + " values, the skeleton " +
                std::to_string(n) + " DOF");
  }
  // One pass over the DOF tests the seed and the bounds (a NaN bound fails lower <= upper) and
  // counts the free DOF; only a failure looks for the first DOF at fault, for the message.
  // The vectors are sized by Fill/resize, which keep their storage: no allocation, and the
  // calls of std::vector's out-of-line assign and resize were ~40 % of this function's ~1.7k
  // instructions on Panda (callgrind).
  const double* seed = problem.seed().data();
  const double* lo = b.lower().data();
  const double* hi = b.upper().data();
  bool valid = true;
  int num_free = 0;
  for (int i = 0; i < n; ++i) {
    valid = valid & std::isfinite(seed[i]) & (lo[i] <= hi[i]);
    num_free += lo[i] != hi[i];
  }
  for (int i = 0; !valid && i < n; ++i) {
    if (!std::isfinite(seed[i])) {
      return fail("seed: value of '" + sk.dof_name(i) + "' is not finite");
    }
    if (!(lo[i] <= hi[i])) {
      return fail("bounds of '" + sk.dof_name(i) + "': NaN or lower > upper");
    }
  }
  auto positive_or_zero = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!positive_or_zero(options.position_tolerance) ||
      !positive_or_zero(options.rotation_tolerance) ||
      !positive_or_zero(options.other_tolerance) ||
      !positive_or_zero(options.constraint_tolerance)) {
    return fail("options: tolerances must be finite and >= 0");
  }
  if (options.max_iterations < 0 || options.max_evaluations < 0 || options.max_restarts < 0 ||
      options.num_solutions < 1 || !(options.time_limit_s >= 0.0)) {
    return fail("options: negative budget (max_iterations, max_evaluations, max_restarts, "
                "time_limit_s) or num_solutions < 1");
  }
  // The free DOF, each DOF's column and the free DOF's bounds, by index into storage sized
  // once (a push_back per DOF was ~10 instructions each, not inlined).
  q_fixed_ = problem.seed();
  Resize(&free_, num_free);
  Resize(&column_of_, n);
  Resize(&locked_, n - num_free);
  lower_.resize(num_free);
  upper_.resize(num_free);
  all_free_ = num_free == n;
  for (int i = 0, f = 0, l = 0; i < n; ++i) {
    if (lo[i] == hi[i]) {  // locked
      q_fixed_[i] = lo[i];
      column_of_[i] = -1;
      locked_[l++] = i;
    } else {
      column_of_[i] = f;
      free_[f] = i;
      lower_[f] = lo[i];
      upper_[f] = hi[i];
      ++f;
    }
  }
  // The evaluations' θ: its locked entries stay those of q_fixed_, so that an evaluation writes
  // only the free ones (ScatterFree; the copy of q_fixed_ and the scatter were ~130
  // instructions an evaluation on Panda, its two finger DOF locked; callgrind).
  q_work_ = q_fixed_;
  // Levels: the user's numbers (automatic: goals 0, preferences 1), compacted to 0 … L−1. One
  // pass checks the priorities and finds the soft terms' numbers and their range; one number
  // (the common case, and every weighted problem) is one level, with no sort or search
  // (callgrind, BM_Solve/near on Panda: ~0.1k instructions a solve).
  const std::vector<Term>& terms = problem.terms();
  const size_t T = terms.size();
  std::vector<int>& number = number_;
  Fill(&number, T, 0);
  int low = 0, high = -1;  // range of the soft terms' numbers (none: high < low)
  for (size_t i = 0; i < T; ++i) {
    const Term& t = terms[i];
    if (t.priority > kMaxPriority) {
      term_level_.clear();
      error_ = t.name + ".priority: must be <= " + std::to_string(kMaxPriority);
      return;
    }
    if (t.hard) continue;
    const int num = options.priorities == Priorities::kWeighted ? 0
                    : t.priority >= 0                           ? t.priority
                    : t.objective->is_preference()              ? 1
                                                                : 0;
    number[i] = num;
    if (high < low) {
      low = high = num;
    } else {
      low = std::min(low, num);
      high = std::max(high, num);
    }
  }
  Fill(&term_level_, T, 0);
  if (high <= low) {  // one level (or no soft term: one empty level 0)
    Fill(&level_number_, 1, high < low ? 0 : low);
  } else {
    level_number_.clear();
    for (size_t i = 0; i < T; ++i) {
      if (!terms[i].hard) level_number_.push_back(number[i]);
    }
    std::sort(level_number_.begin(), level_number_.end());
    level_number_.erase(std::unique(level_number_.begin(), level_number_.end()),
                        level_number_.end());
    for (size_t i = 0; i < T; ++i) {
      if (terms[i].hard) continue;
      term_level_[i] = static_cast<int>(
          std::lower_bound(level_number_.begin(), level_number_.end(), number[i]) -
          level_number_.begin());
    }
  }
  const int L = static_cast<int>(level_number_.size());
  Fill(&level_goals_, L, char{0});
  Fill(&level_begin_, L + 1, 0);
  auto compile = [&options](const Term& t, int row) {
    Compiled c;
    c.term = &t;
    c.size = t.objective->num_residuals();
    c.preference = t.objective->is_preference();
    c.sqrt_w = std::sqrt(t.weight);
    c.pos_tol = t.position_tolerance >= 0 ? t.position_tolerance : options.position_tolerance;
    c.rot_tol = t.rotation_tolerance >= 0 ? t.rotation_tolerance : options.rotation_tolerance;
    c.row = row;
    return c;
  };
  // Soft rows level by level, each level in problem order (one level: the problem's order).
  row_dof_.clear();
  for (int l = 0; l < L; ++l) {
    level_begin_[l] = m_;
    for (size_t i = 0; i < terms.size(); ++i) {
      const Term& t = terms[i];
      if (t.hard || term_level_[i] != l) continue;
      Compiled c = compile(t, m_);
      c.level = l;
      const size_t first = row_dof_.size();
      if (t.objective->AppendRowDofs(&row_dof_) &&
          row_dof_.size() - first == static_cast<size_t>(c.size) &&
          std::all_of(row_dof_.begin() + first, row_dof_.end(),
                      [n](int d) { return d >= 0 && d < n; })) {
        c.row_dofs = static_cast<int>(first);
      } else {
        row_dof_.resize(first);  // not a usable pattern: the rows are treated as dense
      }
      m_ += c.size;
      plain_with_jacobian_ =
          plain_with_jacobian_ && t.objective->residual_independent_of_jacobian();
      soft_.push_back(c);
      if (!c.preference && t.weight > 0.0) level_goals_[l] = 1;
    }
  }
  level_begin_[L] = m_;
  active_levels_ = L;
  // Each level's one-entry form (level_row_columns), from the terms' row DOFs; read by the
  // refinement of levels ≥ 1 only, so not worked out for a problem of one level.
  level_columns_.resize(L);
  for (int l = 0; l < L; ++l) level_columns_[l].clear();
  if (L > 1) dof_taken_.assign(n, 0);
  for (size_t a = 0, b = 0; L > 1 && a < soft_.size(); a = b) {
    const int l = soft_[a].level;
    bool one = true;
    for (b = a; b < soft_.size() && soft_[b].level == l; ++b) one = one && soft_[b].row_dofs >= 0;
    if (!one) continue;
    std::vector<int>& cols = level_columns_[l];
    for (size_t c = a; c < b && one; ++c) {
      const int* d = row_dof_.data() + soft_[c].row_dofs;
      for (int i = 0; i < soft_[c].size && one; ++i) {
        one = !dof_taken_[d[i]];
        dof_taken_[d[i]] = 1;
        cols.push_back(column_of_[d[i]]);
      }
    }
    for (size_t c = a; c < b; ++c) {  // clear the marks for the next level
      const int* d = row_dof_.data() + soft_[c].row_dofs;
      for (int i = 0; i < soft_[c].size; ++i) dof_taken_[d[i]] = 0;
    }
    if (!one) cols.clear();
  }
  r_plain_.resize(m_);
  for (const Term& t : terms) {
    if (!t.hard) continue;
    const Compiled c = compile(t, m_hard_);
    m_hard_ += c.size;
    hard_.push_back(c);
  }
  // J_full_ is zero between evaluations (each clears what its terms wrote): set only for a new
  // shape or after an evaluation cut short (the memset of a 6 × 9 Panda scratch was ~0.12k
  // instructions of a solve at the goal; callgrind).
  if (!all_free_ && (J_full_.rows() != m_ || J_full_.cols() != n || !j_full_zero_)) {
    J_full_.setZero(m_, n);
    j_full_zero_ = true;
  }
  // Forward kinematics only over the segments some term reads (all if any term needs more).
  std::vector<FrameId>& frames = frames_;
  frames.clear();
  bool known = true;
  for (const Term& t : problem.terms()) known = known && t.objective->AppendFrames(&frames);
  // The active segments: recomputed only when the frames differ from the last problem's.
  const bool restrict = known && !frames.empty();
  if (restrict != kin_restricted_ || (restrict && frames != kin_frames_)) {
    kin_.SetActiveFrames(restrict ? frames : std::vector<FrameId>{});
    kin_restricted_ = restrict;
    if (restrict) kin_frames_ = frames;
    kin_valid_ = false;
  }
  // The locked DOF keep their values through a solve: the segments they alone place (a locked
  // floating base, a locked torso) are computed once, not every pass. Measured (callgrind,
  // `ikopt bench`, 300 targets): the Atlas arm (its floating base locked) 93.0k → 84.3k
  // instructions a solve; Panda −0.4 %, iiwa14 and UR5e (nothing locked) +0.2 %.
  if (locked_ != kin_held_) {
    kin_.SetHeldDofs(locked_);
    kin_held_ = locked_;
    kin_valid_ = false;
  }
  // Term types for Report(), asked again only of objectives not seen at that index before.
  type_of_.resize(terms.size());
  type_.resize(terms.size());
  for (size_t i = 0; i < terms.size(); ++i) {
    if (type_of_[i] != terms[i].objective) {
      type_[i] = terms[i].objective->type();
      type_of_[i] = terms[i].objective;
    }
  }
}

Eigen::VectorXd ProblemEvaluator::Full(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (all_free_) return x;
  Eigen::VectorXd q = q_fixed_;
  for (size_t k = 0; k < free_.size(); ++k) q[free_[k]] = x[k];
  return q;
}

Eigen::VectorXd ProblemEvaluator::Reduce(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (all_free_) return q;
  Eigen::VectorXd x(free_.size());
  for (size_t k = 0; k < free_.size(); ++k) x[k] = q[free_[k]];
  return x;
}

void ProblemEvaluator::FullInto(const Eigen::Ref<const Eigen::VectorXd>& x,
                                Eigen::VectorXd* q) const {
  if (all_free_) {
    *q = x;
    return;
  }
  *q = q_fixed_;
  for (size_t k = 0; k < free_.size(); ++k) (*q)[free_[k]] = x[k];
}

void ProblemEvaluator::ReduceInto(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  Eigen::VectorXd* x) const {
  if (all_free_) {
    *x = q;
    return;
  }
  x->resize(static_cast<Eigen::Index>(free_.size()));
  for (size_t k = 0; k < free_.size(); ++k) (*x)[k] = q[free_[k]];
}

bool ProblemEvaluator::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* r,
                                Eigen::MatrixXd* J) {
  ++evaluations_;
  return EvaluateUncounted(x, r, J);
}

bool ProblemEvaluator::CompleteJacobian(const Eigen::Ref<const Eigen::VectorXd>& x,
                                        Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  return EvaluateUncounted(x, r, J);
}

void ProblemEvaluator::ScatterFree(const Eigen::Ref<const Eigen::VectorXd>& x) {
  assert(x.size() == static_cast<Eigen::Index>(free_.size()));
  double* q = q_work_.data();
  const double* v = x.data();
  const int* f = free_.data();
  for (size_t k = 0; k < free_.size(); ++k) q[f[k]] = v[k];
}

bool ProblemEvaluator::EvaluateUncounted(const Eigen::Ref<const Eigen::VectorXd>& x,
                                         Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  if (all_free_) {
    UpdateKinematics(x);
  } else {
    ScatterFree(x);
    UpdateKinematics(q_work_);
  }
  const int m = num_residuals();
  r->resize(m);
  if (J && all_free_) {
    J->setZero(m, skeleton().num_dofs());
  } else if (J) {
    J->resize(m, static_cast<Eigen::Index>(free_.size()));
  }
  bool finite = true;
  const int k = static_cast<int>(free_.size());
  if (J && !all_free_) {
    // An evaluation cut short (an objective that threw) may leave entries the moves below did
    // not clear: start over from zero then.
    if (!j_full_zero_) J_full_.setZero();
    j_full_zero_ = false;
  }
  // The unweighted residuals are kept for Report() at this θ (r_plain_) by an evaluation
  // without J, and by one with J when every soft term writes the same residual either way.
  const bool keep = !J || plain_with_jacobian_;
  for (const Compiled& c : soft_) {
    if (c.level >= active_levels_) break;  // rows are ordered by level
    auto rs = r->segment(c.row, c.size);
    if (!J) {
      c.term->objective->Evaluate(kin_, rs, nullptr);
    } else if (all_free_) {
      Eigen::Ref<Eigen::MatrixXd> Jb = J->middleRows(c.row, c.size);
      c.term->objective->Evaluate(kin_, rs, &Jb);
      if (c.sqrt_w != 1.0) Jb *= c.sqrt_w;
    } else if (c.row_dofs >= 0) {
      // One entry per row: evaluate, scale and move it into J (rows zeroed), clearing it.
      const int* d = row_dof_.data() + c.row_dofs;
      Eigen::Ref<Eigen::MatrixXd> Jb = J_full_.middleRows(c.row, c.size);
      c.term->objective->Evaluate(kin_, rs, &Jb);
      auto Jr = J->middleRows(c.row, c.size);
      Jr.setZero();
      for (int i = 0; i < c.size; ++i) {
        double& e = J_full_(c.row + i, d[i]);
        const double v = c.sqrt_w != 1.0 ? e * c.sqrt_w : e;
        e = 0.0;
        const int col = column_of_[d[i]];
        if (col >= 0) Jr(i, col) = v;
        finite = finite && std::isfinite(v);
      }
    } else {
      // The term's rows of J_full_ (zero, as Objective::Evaluate's contract asks) evaluated,
      // their free columns moved into J and left zero by the move, and the locked ones cleared:
      // clearing all n columns by std::fill_n was ~1k instructions an evaluation on the Atlas
      // arm (16 free of 36 DOF; callgrind).
      const Eigen::Index ld_full = J_full_.rows(), ld = J->rows();
      double* full = J_full_.data() + c.row;
      Eigen::Ref<Eigen::MatrixXd> Jb = J_full_.middleRows(c.row, c.size);
      c.term->objective->Evaluate(kin_, rs, &Jb);
      finite = MoveFreeColumns(c.size, full, ld_full, free_.data(), k, c.sqrt_w,
                               J->data() + c.row, ld) &&
               finite;
      ClearColumns(c.size, full, ld_full, locked_.data(), static_cast<int>(locked_.size()));
    }
    if (keep) CopyRows(c.size, rs.data(), r_plain_.data() + c.row);
    if (c.sqrt_w != 1.0) rs *= c.sqrt_w;
  }
  if (J && !all_free_) j_full_zero_ = true;
  if (keep) plain_levels_ = std::max(plain_levels_, active_levels_);
  if (!AllFinite(*r)) return false;
  if (J && all_free_) return AllFinite(*J);
  return finite;
}

bool ProblemEvaluator::EvaluateHard(const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::VectorXd* c, Eigen::MatrixXd* Jc) {
  ScatterFree(x);
  UpdateKinematics(q_work_);
  c->resize(m_hard_);
  Eigen::MatrixXd& Jf = J_hard_full_;
  if (Jc) Jf.setZero(m_hard_, skeleton().num_dofs());
  for (const Compiled& h : hard_) {
    auto cs = c->segment(h.row, h.size);
    if (Jc) {
      Eigen::Ref<Eigen::MatrixXd> Jb = Jf.middleRows(h.row, h.size);
      h.term->objective->Evaluate(kin_, cs, &Jb);
    } else {
      h.term->objective->Evaluate(kin_, cs, nullptr);
    }
  }
  if (Jc) {
    Jc->resize(m_hard_, free_.size());
    for (size_t k = 0; k < free_.size(); ++k) Jc->col(k) = Jf.col(free_[k]);
  }
  return AllFinite(*c) && (!Jc || AllFinite(*Jc));
}

bool ProblemEvaluator::Within(const Compiled& c,
                              const Eigen::Ref<const Eigen::VectorXd>& r_unweighted) const {
  // Soft terms only (soft_): the test of Within(Term, ...) below without its second look at
  // is_preference() and the hard branch.
  if (c.preference) return true;
  return SoftWithin(c.term->objective->ErrorOf(r_unweighted), c.pos_tol, c.rot_tol);
}

bool ProblemEvaluator::SoftWithin(const GoalError& e, double pos_tol, double rot_tol) const {
  return e.position <= pos_tol && e.rotation <= rot_tol && e.other <= options_->other_tolerance;
}

bool ProblemEvaluator::Within(const Term& t, double pos_tol, double rot_tol, const GoalError& e,
                              const Eigen::Ref<const Eigen::VectorXd>& r_unweighted) const {
  if (t.objective->is_preference()) return true;
  if (t.hard) {
    return r_unweighted.size() == 0 || r_unweighted.cwiseAbs().maxCoeff() <= t.hard_tolerance;
  }
  return SoftWithin(e, pos_tol, rot_tol);
}

bool ProblemEvaluator::GoalsMet(const Eigen::VectorXd& r) const {
  for (const Compiled& c : soft_) {
    if (c.level >= active_levels_) break;
    if (c.preference) continue;
    if (c.sqrt_w == 0.0) continue;  // a zero-weight goal is switched off
    if (c.sqrt_w == 1.0) {
      if (!Within(c, r.segment(c.row, c.size))) return false;
    } else {
      scratch_ = r.segment(c.row, c.size) / c.sqrt_w;
      if (!Within(c, scratch_)) return false;
    }
  }
  return true;
}

bool ProblemEvaluator::LevelGoalsMet(const Eigen::VectorXd& r, int l) const {
  for (const Compiled& c : soft_) {
    if (c.level != l || c.preference || c.sqrt_w == 0.0) continue;
    scratch_ = r.segment(c.row, c.size) / c.sqrt_w;
    if (!Within(c, scratch_)) return false;
  }
  return true;
}

void ProblemEvaluator::Report(const Eigen::VectorXd& q, SolveResult* result) {
  double bounds_violation, linear_violation;
  ReportViolations(q, result, &bounds_violation, &linear_violation);
}

void ProblemEvaluator::ReportViolations(const Eigen::VectorXd& q, SolveResult* result,
                                        double* bounds_violation, double* linear_violation) {
  UpdateKinematics(q);
  // In place: the reports' strings and vectors keep their storage from an earlier Report.
  result->terms.resize(problem_->terms().size());
  result->cost = 0.0;
  result->levels.assign(num_levels(), LevelReport{});
  for (int l = 0; l < num_levels(); ++l) {
    result->levels[l].level = level_number_[l];
    result->levels[l].has_goals = level_goals_[l];
    result->levels[l].converged = true;
  }
  // The residuals kept by an evaluation without J at this θ (r_plain_), then the others below.
  for (const Compiled& c : soft_) {
    if (c.level >= plain_levels_) break;  // rows are ordered by level
    result->terms[c.term - problem_->terms().data()].residual = r_plain_.segment(c.row, c.size);
  }
  for (size_t i = 0; i < problem_->terms().size(); ++i) {
    const Term& t = problem_->terms()[i];
    TermReport& rep = result->terms[i];
    // Compared first: a result reused for the same problem holds them already (an assign
    // of a short string costs ~50 instructions, the comparison ~15).
    if (rep.name != t.name) rep.name = t.name;
    if (rep.type != type_[i]) rep.type = type_[i];
    rep.weight = t.weight;
    rep.hard = t.hard;
    rep.preference = t.objective->is_preference();
    if (t.hard || term_level_[i] >= plain_levels_) {
      EvaluateObjective(*t.objective, kin_, &rep.residual, nullptr);
    }
    rep.cost = t.weight * rep.residual.squaredNorm();
    rep.error = t.objective->ErrorOf(rep.residual);
    rep.satisfied =
        (t.weight == 0.0 && !t.hard) ||
        Within(t, t.position_tolerance >= 0 ? t.position_tolerance : options_->position_tolerance,
               t.rotation_tolerance >= 0 ? t.rotation_tolerance : options_->rotation_tolerance,
               rep.error, rep.residual);
    rep.level = t.hard ? level_number_[0] : level_number_[term_level_[i]];
    if (!t.hard) {
      result->cost += rep.cost;
      LevelReport& lr = result->levels[term_level_[i]];
      lr.cost += rep.cost;
      if (!rep.preference && !rep.satisfied) lr.converged = false;
    }
  }
  *bounds_violation = problem_->bounds().Violation(q);
  *linear_violation = problem_->linear_constraints().MaxViolation(q);
  result->max_constraint_violation = std::max(*bounds_violation, *linear_violation);
}

bool ProblemEvaluator::Feasible(const Eigen::VectorXd& q, SolveResult* report, int levels) {
  SolveResult local;
  SolveResult& tmp = report ? *report : local;
  double bounds_violation, linear_violation;
  ReportViolations(q, &tmp, &bounds_violation, &linear_violation);
  return SatisfiesGiven(bounds_violation, linear_violation, tmp, levels);
}

bool ProblemEvaluator::Satisfies(const Eigen::VectorXd& q, const SolveResult& report,
                                 int levels) const {
  return SatisfiesGiven(problem_->bounds().Violation(q),
                        problem_->linear_constraints().MaxViolation(q), report, levels);
}

bool ProblemEvaluator::SatisfiesGiven(double bounds_violation, double linear_violation,
                                      const SolveResult& report, int levels) const {
  if (bounds_violation > 0.0) return false;
  if (linear_violation > options_->constraint_tolerance) return false;
  for (size_t i = 0; i < report.terms.size(); ++i) {
    const bool judged = levels < 0 || problem_->terms()[i].hard || term_level_[i] < levels;
    if (judged && !report.terms[i].satisfied) return false;
  }
  return true;
}

}  // namespace ikopt
