// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/level_refinement.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "solver/small_dense.h"

namespace ikopt {
namespace {

constexpr double kHeldRelative = 1e-6;  // a held level may grow by this fraction …
constexpr double kHeldAbsolute = 1e-9;  // … plus this much (weighted residual norm)
constexpr double kStationary = 1e-6;    // projected gradient below this fraction of its first
constexpr int kCorrections = 3;         // second-order corrections per trial, at least …
constexpr int kMaxCorrections = 8;      // … and at most
constexpr double kPredictedGain = 1e-8;  // a step predicted to gain less is not taken

// Rows [begin, begin + count) of J into *out (resized only when its shape differs): column by
// column, both column-major (Eigen's assignment of a block of rows goes entry by entry; callgrind
// ~300 instructions for 6 × 7, against ~100 here).
void RowsInto(const Eigen::MatrixXd& J, int begin, int count, Eigen::MatrixXd* out) {
  out->resize(count, J.cols());
  for (Eigen::Index j = 0; j < J.cols(); ++j) {
    std::copy_n(J.col(j).data() + begin, count, out->col(j).data());
  }
}

// *y += Aᵀ x and *y = S x for a symmetric S, by the unrolled dot products of the columns
// (small_dense.h): Eigen's general matrix–vector kernel at these run-time sizes (7 × 7, 6 × 7)
// costs ~500 instructions a product, these ~120 (callgrind, iiwa14 with the posture at level 1).
void AddTransposeTimes(const Eigen::MatrixXd& A, const Eigen::VectorXd& x, Eigen::VectorXd* y) {
  const int rows = static_cast<int>(A.rows());
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    (*y)[j] += small_dense::Dot(A.col(j).data(), x.data(), rows);
  }
}
void SymmetricTimes(const Eigen::MatrixXd& S, const Eigen::VectorXd& x, Eigen::VectorXd* y) {
  const int n = static_cast<int>(S.rows());
  y->resize(n);
  for (int i = 0; i < n; ++i) (*y)[i] = small_dense::Dot(S.col(i).data(), x.data(), n);
}

// The held rows h(x) and M = ∂h/∂x: the soft rows of the levels above, the hard terms, the
// linear equalities and the linear inequalities that are active (or nearly so).
class HeldRows {
 public:
  // For the rows above `level` of ev's problem (storage reused from an earlier use).
  void Reset(ProblemEvaluator& ev, int level) {
    ev_ = &ev;
    soft_rows_ = ev.level_begin(level);
    const std::vector<int>& free = ev.free_dofs();
    column_of_.assign(ev.skeleton().num_dofs(), -1);
    for (size_t k = 0; k < free.size(); ++k) column_of_[free[k]] = static_cast<int>(k);
  }

  // From an evaluation (r, J at x over levels ≤ l): fills h, M.
  bool Build(const Eigen::VectorXd& x, const Eigen::VectorXd& r, const Eigen::MatrixXd& J) {
    const int k = static_cast<int>(x.size());
    const int mh = ev_->num_hard_residuals();
    if (mh > 0 && !ev_->EvaluateHard(x, &c_, &Jc_)) return false;
    const auto& lin = ev_->problem().linear_constraints().all();
    Eigen::VectorXd q;
    if (!lin.empty()) q = ev_->Full(x);
    active_.clear();
    for (size_t i = 0; i < lin.size(); ++i) {
      const double v = lin[i].Value(q);
      if (lin[i].sense == LinearConstraint::Sense::kEqual || v >= -1e-9) {
        active_.push_back({static_cast<int>(i), v});
      }
    }
    const int p = soft_rows_ + mh + static_cast<int>(active_.size());
    h_.resize(p);
    if (p == soft_rows_) {
      RowsInto(J, 0, soft_rows_, &M_);
    } else {
      M_.setZero(p, k);
      M_.topRows(soft_rows_) = J.topRows(soft_rows_);
    }
    h_.head(soft_rows_) = r.head(soft_rows_);
    if (mh > 0) {
      h_.segment(soft_rows_, mh) = c_;
      M_.middleRows(soft_rows_, mh) = Jc_;
    }
    for (size_t a = 0; a < active_.size(); ++a) {
      const LinearConstraint& lc = lin[active_[a].first];
      const int row = soft_rows_ + mh + static_cast<int>(a);
      h_[row] = active_[a].second;
      for (size_t j = 0; j < lc.dofs.size(); ++j) {
        const int col = column_of_[lc.dofs[j]];
        if (col >= 0) M_(row, col) += lc.coeffs[j];
      }
    }
    return true;
  }
  const Eigen::VectorXd& h() const { return h_; }
  const Eigen::MatrixXd& M() const { return M_; }

 private:
  ProblemEvaluator* ev_ = nullptr;
  int soft_rows_ = 0;
  std::vector<int> column_of_;
  Eigen::VectorXd c_, h_;
  Eigen::MatrixXd Jc_, M_;
  std::vector<std::pair<int, double>> active_;
};

// |r_j|: the norm of level j's rows of a stacked residual.
double LevelNorm(const ProblemEvaluator& ev, const Eigen::VectorXd& r, int j) {
  return r.segment(ev.level_begin(j), ev.level_begin(j + 1) - ev.level_begin(j)).norm();
}

// The block of a square matrix on the rows and columns of F, into *out.
void BlockInto(const Eigen::MatrixXd& A, const std::vector<int>& F, Eigen::MatrixXd* out) {
  out->resize(static_cast<Eigen::Index>(F.size()), static_cast<Eigen::Index>(F.size()));
  for (size_t a = 0; a < F.size(); ++a) {
    for (size_t b = 0; b < F.size(); ++b) (*out)(a, b) = A(F[a], F[b]);
  }
}

// Arms (≤ kSmall variables and rows) take the small paths: the null-space form on Eigen
// matrices of at most N = kSmall rows and columns (stack storage), the range-space form and
// the corrections on the hand-written kernels of namespace small.
constexpr int kSmall = 16;

template <int N>
using SmallMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, N, N>;
template <int N>
using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, N, 1>;

// Minimum-norm Gauss–Newton corrections −Mᵀ(MMᵀ + εI)⁻¹ h (over the columns of M), with
// M Mᵀ factored once for any number of right-hand sides (Correction() below takes the small
// kernels on arms).
class MinimumNormSolver {
 public:
  explicit MinimumNormSolver(const Eigen::MatrixXd& M) : M_(M) {
    if (M.rows() == 0) return;
    // Big problems: the symmetric rank-k update (half the products of M Mᵀ; the LDLT reads
    // the lower triangle only). Arms keep the general product, so their answers stay as they
    // were to the bit.
    Eigen::MatrixXd S;
    if (M.cols() > kSmall) {
      S.setZero(M.rows(), M.rows());
      S.selfadjointView<Eigen::Lower>().rankUpdate(M);
    } else {
      S = M * M.transpose();
    }
    const double eps = 1e-14 * std::max(1.0, S.diagonal().maxCoeff());
    S.diagonal().array() += eps;
    ldlt_.compute(S);
  }
  Eigen::VectorXd Correction(const Eigen::VectorXd& h) const {
    if (M_.rows() == 0) return Eigen::VectorXd::Zero(M_.cols());
    return -M_.transpose() * ldlt_.solve(h);
  }

 private:
  const Eigen::MatrixXd& M_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

// One step of the header on the free columns, by the null-space method. A rank-revealing QR
// of Mᵀ (pivots below 1e-10 of the largest count as zero), Mᵀ P = [Q₁ Q₂] [R₁₁ R₁₂; 0 0], gives
// both parts: the correction δ_h = −Q₁ R₁₁⁻ᵀ (Pᵀh)₁ (M δ_h = −h on the independent rows, least
// norm) and the level step Δ = Q₂ z with (Q₂ᵀ B Q₂ + μ I) z = −Q₂ᵀ g, B = J_lᵀ J_l + C,
// g = J_lᵀ (r_l + J_l δ_h). Also returns |Q₂ᵀ g|∞ (the gradient projected on the null space)
// and least-squares multipliers λ (Mᵀλ = −(B Δ + g) on the row space; zero on dependent rows)
// for the secant update.
struct Step {
  // δ_h + Δ on the free columns (its first n entries: the small path only grows it); λ
  Eigen::VectorXd delta, lambda;
  double projected_gradient = 0.0;
  bool ok = false;
};

// Big problems whose level has a diagonal Gauss–Newton matrix (posture and smoothness rows:
// one non-zero per row, no two rows on one column): the range-space form of the same step,
// with H = J_lᵀJ_l + μI diagonal: Δ = −H⁻¹(g + Mᵀλ), (M H⁻¹ Mᵀ + εI) λ = −M H⁻¹ g, a p × p
// system instead of a factorisation of the null space. No learnt curvature on this path.
constexpr int kRangeSpaceMinVariables = 24;

// A level's Jacobian J_l whose every row and every column holds at most one non-zero (posture
// and smoothness rows: a permuted diagonal; NaN counts as a non-zero), kept as those entries:
// entry(j) and row(j) of column j (0 and −1 for an empty column). Its products J_l v and J_lᵀw
// then take one multiplication per column instead of one per entry (the dense products' sums
// of one non-zero term and zeros, so the same values but for the sign of a zero). Found by a
// scan of J_l (Detect: the big problems' diagonal form) or read at the places the evaluator
// knows from the terms (FromColumns: the refinement's products on every level, callgrind
// ~40 instructions against Detect's ~800 on a 7 × 7 level).
// Storage is reused between calls (no allocation once it has held a matrix of that size).
class OneEntryRows {
 public:
  // Reads Jl (column by column, the storage order: one vectorisable count per column and a
  // search only in the columns with an entry); false unless it is of that form.
  bool Detect(const Eigen::MatrixXd& Jl) {
    rows_ = static_cast<int>(Jl.rows());
    const int cols = static_cast<int>(Jl.cols());
    if (static_cast<int>(entry_.size()) != cols) {
      entry_.resize(cols);
      row_.resize(cols);
    }
    if (static_cast<int>(taken_.size()) != rows_) taken_.resize(rows_);
    std::fill(taken_.begin(), taken_.end(), 0);
    ok_ = false;
    const double* col = Jl.data();
    for (int j = 0; j < cols; ++j, col += rows_) {
      int count = 0, at = -1;
      for (int i = 0; i < rows_; ++i) {
        const bool nz = col[i] != 0.0;
        count += nz;
        at = nz ? i : at;
      }
      if (count > 1) return false;
      row_[j] = at;
      entry_[j] = 0.0;
      if (count == 0) continue;
      if (taken_[at]) return false;
      taken_[at] = 1;
      entry_[j] = col[at];
    }
    ok_ = true;
    return true;
  }
  // From the level's declared form (ProblemEvaluator::level_row_columns: the column of each row,
  // −1 for none), the entries read from Jl at those places; false if `column_of_row` is empty.
  bool FromColumns(const Eigen::MatrixXd& Jl, const std::vector<int>& column_of_row) {
    rows_ = static_cast<int>(Jl.rows());
    const int cols = static_cast<int>(Jl.cols());
    ok_ = !column_of_row.empty() && static_cast<int>(column_of_row.size()) == rows_;
    if (!ok_) return false;
    if (static_cast<int>(entry_.size()) != cols) {
      entry_.resize(cols);
      row_.resize(cols);
    }
    std::fill(row_.begin(), row_.end(), -1);
    std::fill(entry_.begin(), entry_.end(), 0.0);
    for (int i = 0; i < rows_; ++i) {
      const int j = column_of_row[i];
      if (j < 0) continue;
      row_[j] = i;
      entry_[j] = Jl(i, j);
    }
    return true;
  }
  bool ok() const { return ok_; }
  int cols() const { return static_cast<int>(entry_.size()); }
  double entry(int j) const { return entry_[j]; }
  int row(int j) const { return row_[j]; }
  // out = J_l v (out and v of J_l's rows and columns).
  void Times(const double* v, double* out) const {
    std::fill(out, out + rows_, 0.0);
    for (int j = 0; j < cols(); ++j) {
      if (row_[j] >= 0) out[row_[j]] = entry_[j] * v[j];
    }
  }
  // out = J_lᵀ w.
  void TransposeTimes(const double* w, double* out) const {
    for (int j = 0; j < cols(); ++j) out[j] = row_[j] >= 0 ? entry_[j] * w[row_[j]] : 0.0;
  }

 private:
  bool ok_ = false;
  int rows_ = 0;
  std::vector<double> entry_;
  std::vector<int> row_;
  std::vector<char> taken_;
};

// *out = J_l v and J_lᵀ w, by the entries when `one` holds J_l's (one.ok()), else dense.
void LevelTimes(const Eigen::MatrixXd& Jl, const OneEntryRows* one, const Eigen::VectorXd& v,
                Eigen::VectorXd* out) {
  if (one && one->ok()) {
    out->resize(Jl.rows());
    one->Times(v.data(), out->data());
  } else {
    out->noalias() = Jl * v;
  }
}
void LevelTransposeTimes(const Eigen::MatrixXd& Jl, const OneEntryRows* one,
                         const Eigen::VectorXd& w, Eigen::VectorXd* out) {
  if (one && one->ok()) {
    out->resize(Jl.cols());
    one->TransposeTimes(w.data(), out->data());
  } else {
    out->noalias() = Jl.transpose() * w;
  }
}

// True if Jl is of OneEntryRows's form; then diag = the squared entries by column (J_lᵀJ_l) and
// row_of[j] = the row of column j's entry, −1 for an empty column. From `known` when it holds
// Jl's entries (known->ok()), else by a scan of Jl.
bool DiagonalNormalMatrix(const Eigen::MatrixXd& Jl, const OneEntryRows* known,
                          Eigen::VectorXd* diag, std::vector<int>* row_of) {
  OneEntryRows scanned;
  const OneEntryRows* one = known;
  if (!(known && known->ok())) {
    if (!scanned.Detect(Jl)) return false;
    one = &scanned;
  }
  diag->resize(one->cols());
  row_of->resize(one->cols());
  for (int j = 0; j < one->cols(); ++j) {
    (*diag)[j] = one->entry(j) * one->entry(j);
    (*row_of)[j] = one->row(j);
  }
  return true;
}

// Lower triangles of G = M Mᵀ and S = M diag(hinv) Mᵀ (p × p, p = M's rows), each entry summed
// over the non-zeros of the sparser of its two rows, in column order: the held rows of a figure
// are mostly chains (a foot, an arm) over a few of its columns. The non-zeros are collected row
// by row (CSR) in one pass over M's columns.
void SparseGrams(const Eigen::MatrixXd& M, const Eigen::VectorXd& hinv, Eigen::MatrixXd* G,
                 Eigen::MatrixXd* S) {
  const int p = static_cast<int>(M.rows()), n = static_cast<int>(M.cols());
  std::vector<int> start(p + 1, 0), cols;
  for (int j = 0; j < n; ++j) {
    for (int a = 0; a < p; ++a) start[a + 1] += M(a, j) != 0.0;
  }
  for (int a = 0; a < p; ++a) start[a + 1] += start[a];
  cols.resize(start[p]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int j = 0; j < n; ++j) {
    for (int a = 0; a < p; ++a) {
      if (M(a, j) != 0.0) cols[fill[a]++] = j;
    }
  }
  G->setZero(p, p);
  S->setZero(p, p);
  for (int a = 0; a < p; ++a) {
    for (int b = 0; b <= a; ++b) {
      const int sr = start[a + 1] - start[a] <= start[b + 1] - start[b] ? a : b;
      const int o = sr == a ? b : a;
      double sg = 0.0, ss = 0.0;
      for (int t = start[sr]; t < start[sr + 1]; ++t) {
        const int j = cols[t];
        const double prod = M(sr, j) * M(o, j);
        sg += prod;
        ss += prod * hinv[j];
      }
      (*G)(a, b) = sg;
      (*S)(a, b) = ss;
    }
  }
}

// Big problems whose level is a diagonal part plus a few other rows (posture and smoothness
// rows, one non-zero each, with a tracked foot's or a ramped goal's rows): H = E + RᵀR with
// E = D + μI diagonal (D: the squares of the one-entry rows, by column) and R the r ≤
// kLowRankRows other rows, so H⁻¹ v = E⁻¹v − E⁻¹Rᵀ K⁻¹ R E⁻¹ v with K = I + R E⁻¹ Rᵀ (r × r,
// Sherman–Morrison–Woodbury): the range-space step costs O(n r (r + p)) instead of the n × n
// Cholesky of the dense form (n³/3: 3.4 M multiply–adds at n = 216).
constexpr int kLowRankRows = 24;

// True if all rows of Jl but at most kLowRankRows hold at most one non-zero, and every column
// has D_j ≥ 1e-8 of the largest squared column of R (the other rows)
// (H⁻¹ by the Woodbury form then loses at most ~1e8 ε to cancellation; a level of a hand goal
// alone, D = 0, takes the dense form); then e = D (the squares of the one-entry rows' entries,
// summed by column) and *dense = the other rows.
bool DiagonalPlusFewRows(const Eigen::MatrixXd& Jl, Eigen::VectorXd* e, std::vector<int>* dense) {
  const int rows = static_cast<int>(Jl.rows()), cols = static_cast<int>(Jl.cols());
  std::vector<int> count(rows, 0);
  for (int j = 0; j < cols; ++j) {
    const double* col = Jl.data() + static_cast<Eigen::Index>(j) * rows;
    for (int i = 0; i < rows; ++i) count[i] += col[i] != 0.0;
  }
  dense->clear();
  for (int i = 0; i < rows; ++i) {
    if (count[i] > 1) dense->push_back(i);
  }
  if (static_cast<int>(dense->size()) > kLowRankRows) return false;
  e->setZero(cols);
  double rmax = 0.0;
  for (int j = 0; j < cols; ++j) {
    const double* col = Jl.data() + static_cast<Eigen::Index>(j) * rows;
    double rj = 0.0;
    for (int i = 0; i < rows; ++i) {
      if (count[i] == 1 && col[i] != 0.0) (*e)[j] += col[i] * col[i];
      if (count[i] > 1) rj += col[i] * col[i];
    }
    rmax = std::max(rmax, rj);
  }
  for (int j = 0; j < cols; ++j) {
    if (!((*e)[j] >= 1e-8 * rmax)) return false;
  }
  return true;
}

// The range-space step (RangeSpaceStep's, without learnt curvature) with H⁻¹ applied by the
// Woodbury form above. False (nothing written) if K or M H⁻¹ Mᵀ cannot be factored or a value
// is not finite: the caller takes the dense form.
bool DiagonalPlusLowRankStep(const Eigen::MatrixXd& Jl, const Eigen::VectorXd& e,
                             const std::vector<int>& dense, const Eigen::VectorXd& rl,
                             const Eigen::VectorXd& h, const Eigen::MatrixXd& M, double mu,
                             Step* out) {
  using Mat = Eigen::MatrixXd;
  using Vec = Eigen::VectorXd;
  const int nf = static_cast<int>(Jl.cols()), p = static_cast<int>(M.rows());
  const int r = static_cast<int>(dense.size());
  const Vec einv = (e.array() + mu).inverse().matrix();
  Mat R(r, nf);
  for (int a = 0; a < r; ++a) R.row(a) = Jl.row(dense[a]);
  const Mat ERt = einv.asDiagonal() * R.transpose();  // E⁻¹Rᵀ, n × r
  Mat K = Mat::Identity(r, r);
  K.noalias() += R * ERt;
  Eigen::LLT<Mat> kllt(K);
  if (r > 0 && kllt.info() != Eigen::Success) return false;
  auto hinv = [&](const Vec& v) {  // H⁻¹ v
    Vec out_v = einv.cwiseProduct(v);
    if (r > 0) out_v.noalias() -= ERt * kllt.solve(R * out_v);
    return out_v;
  };
  // δ_h and the projection as the diagonal form (M Mᵀ over the sparser rows, one LDLT).
  Mat G, S;
  SparseGrams(M, einv, &G, &S);
  Eigen::LDLT<Mat> mm;
  Vec dh = Vec::Zero(nf);
  if (p > 0) {
    G.diagonal().array() += 1e-14 * std::max(1.0, G.diagonal().maxCoeff());
    mm.compute(G);
    dh = -(M.transpose() * mm.solve(h));
  }
  Vec w = rl;
  w.noalias() += Jl * dh;
  const Vec g = Jl.transpose() * w;
  const Vec Hg = hinv(g);
  Step st;
  st.projected_gradient = p > 0 ? (g - M.transpose() * mm.solve(M * g)).cwiseAbs().maxCoeff()
                                : g.cwiseAbs().maxCoeff();
  if (p > 0) {
    // S = M E⁻¹ Mᵀ − B K⁻¹ Bᵀ, B = M E⁻¹ Rᵀ (lower triangle of the first term from
    // SparseGrams, made full here).
    S.triangularView<Eigen::StrictlyUpper>() = S.transpose().triangularView<Eigen::StrictlyUpper>();
    if (r > 0) {
      const Mat B = M * ERt;
      S.noalias() -= B * kllt.solve(B.transpose());
    }
    S.diagonal().array() += 1e-14 * std::max(1e-300, S.diagonal().cwiseAbs().maxCoeff());
    Eigen::LDLT<Mat> ldlt(S);
    if (ldlt.info() != Eigen::Success) return false;
    st.lambda = -ldlt.solve(M * Hg);
    st.delta = dh - hinv(g + M.transpose() * st.lambda);
  } else {
    st.lambda.resize(0);
    st.delta = -Hg;
  }
  st.ok = st.delta.allFinite() && st.lambda.allFinite();
  if (!st.ok) return false;
  *out = std::move(st);
  return true;
}

// The null-space form (see SmallMat for N).
template <int N>
Step NullSpaceStep(const Eigen::MatrixXd& Jl_in, const Eigen::MatrixXd& C_in, bool use_c,
                   const Eigen::VectorXd& rl_in, const Eigen::VectorXd& h_in,
                   const Eigen::MatrixXd& M_in, double mu) {
  using Mat = SmallMat<N>;
  using Vec = SmallVec<N>;
  const Mat Jl = Jl_in, M = M_in;
  const Vec rl = rl_in, h = h_in;
  Mat C;
  if (use_c) C = C_in;
  Step out;
  const int nf = static_cast<int>(Jl.cols());
  const int p = static_cast<int>(M.rows());
  Mat Q;
  Eigen::ColPivHouseholderQR<Mat> qr;
  int rank = 0;
  Vec dh = Vec::Zero(nf);
  if (p > 0) {
    qr.setThreshold(1e-10);
    qr.compute(M.transpose());
    rank = static_cast<int>(qr.rank());
    Q = qr.householderQ();
    if (rank > 0) {
      const Vec ph = qr.colsPermutation().transpose() * h;
      const Vec w = qr.matrixR()
                        .topLeftCorner(rank, rank)
                        .transpose()
                        .template triangularView<Eigen::Lower>()
                        .solve(-ph.head(rank));
      dh.noalias() = Q.leftCols(rank) * w;
    }
  }
  const int nz = nf - rank;
  const Vec g = Jl.transpose() * (rl + Jl * dh);
  out.lambda = Eigen::VectorXd::Zero(p);
  if (nz == 0) {  // the levels above leave no freedom
    out.delta = dh;
    out.ok = dh.allFinite();
    return out;
  }
  Mat Z;
  if (p > 0) {
    Z = Q.rightCols(nz);
  } else {
    Z = Mat::Identity(nf, nf);
  }
  const Vec gz = Z.transpose() * g;
  out.projected_gradient = gz.cwiseAbs().maxCoeff();
  const Mat JZ = Jl * Z;
  Mat Hz = JZ.transpose() * JZ;
  if (use_c) Hz.noalias() += Z.transpose() * C * Z;
  Hz.diagonal().array() += mu;
  Eigen::LLT<Mat> llt(Hz);
  if (llt.info() != Eigen::Success) return out;
  const Vec step = -(Z * llt.solve(gz));
  if (rank > 0) {
    Vec g_model = g + Jl.transpose() * (Jl * step);
    if (use_c) g_model.noalias() += C * step;
    const Vec w = qr.matrixR()
                      .topLeftCorner(rank, rank)
                      .template triangularView<Eigen::Upper>()
                      .solve(-(Q.leftCols(rank).transpose() * g_model));
    Vec lp = Vec::Zero(p);
    lp.head(rank) = w;
    out.lambda = Vec(qr.colsPermutation() * lp);
  }
  out.delta = dh + step;
  out.ok = out.delta.allFinite() && out.lambda.allFinite();
  return out;
}

// The rows of M that constrain the step (not zero: a zero row is a one-sided goal away from its
// bound) into rows[0 … q−1]; returns q, or −1 if a zero row has h ≠ 0 (the correction could
// not reach it). rows holds at least M.rows() entries.
int ConstrainingRows(const Eigen::MatrixXd& M, const Eigen::VectorXd& h, int* rows) {
  int q = 0;
  for (int i = 0; i < M.rows(); ++i) {
    if (M.row(i).squaredNorm() > 0.0) {
      rows[q++] = i;
    } else if (h[i] != 0.0) {
      return -1;
    }
  }
  return q;
}

// The rows of a positive semi-definite S (q × q) kept by a Cholesky with diagonal pivoting: at
// each step the largest remaining pivot, until it is at most 1e-10 of S's largest diagonal
// entry (the rest are combinations of the kept rows to that precision). In pivot order.
std::vector<int> IndependentRows(const Eigen::MatrixXd& S) {
  const int q = static_cast<int>(S.rows());
  Eigen::MatrixXd R = S;
  std::vector<int> left(q), kept;
  for (int i = 0; i < q; ++i) left[i] = i;
  const double tol = 1e-10 * S.diagonal().cwiseAbs().maxCoeff();
  while (!left.empty()) {
    size_t best = 0;
    for (size_t a = 1; a < left.size(); ++a) {
      if (R(left[a], left[a]) > R(left[best], left[best])) best = a;
    }
    const int piv = left[best];
    const double d = R(piv, piv);
    if (!(d > tol)) break;
    kept.push_back(piv);
    left.erase(left.begin() + static_cast<long>(best));
    for (int i : left) {  // Schur complement on the rows and columns left
      const double f = R(i, piv) / d;
      for (int j : left) R(i, j) -= f * R(piv, j);
    }
  }
  return kept;
}

// The same step in range-space form (big problems; arms: small::RangeSpaceStep), with
// H = J_lᵀJ_l (+ C) + μI when H is positive definite: one n × n Cholesky and p × p systems
// instead of a rank-revealing QR of Mᵀ, the full Q and the products with Q₂ (the null-space
// form's cost on 25–66 variables):
//   δ_h = −Mᵀ(MMᵀ)⁻¹h,  g = J_lᵀ(r_l + J_l δ_h),  (M H⁻¹ Mᵀ) λ = −M H⁻¹ g,  Δ = −H⁻¹(g + Mᵀλ).
// Equal to the null-space step when M has full row rank. Rows that depend on others (M H⁻¹ Mᵀ
// singular: two goals on one chain, a row whose DOFs are all held elsewhere) are found by a
// Cholesky of M H⁻¹ Mᵀ with diagonal pivoting (IndependentRows) and get λ = 0, as the
// null-space form's rank-revealing QR gives them; the step is the same, since M Δ = −h on the
// independent rows holds on the others. Measured (callgrind, the 246-channel finger rig with
// mass, the whole clip): 3 108 steps on 48 variables fell back to the null-space form after a
// singular M H⁻¹ Mᵀ (q = 6–9 rows of rank one less), 39 % of the clip's instructions.
// Returns false (and leaves *out alone) when H is not positive definite or no row is
// independent: the caller then takes the null-space form. Rows of M that are zero (a one-sided
// goal away from its bound) constrain nothing and are left out; their h must be 0 too, or the
// correction could not reach them (then: false).
bool RangeSpaceStep(const Eigen::MatrixXd& Jl_in, const Eigen::MatrixXd& C_in, bool use_c,
                    const Eigen::VectorXd& rl_in, const Eigen::VectorXd& h_in,
                    const Eigen::MatrixXd& M_in, double mu, Step* out) {
  using Mat = Eigen::MatrixXd;
  using Vec = Eigen::VectorXd;
  const int nf = static_cast<int>(Jl_in.cols());
  const int p = static_cast<int>(M_in.rows());
  Mat H;
  if (nf > kSmall) {  // the lower triangle by a rank-k update (the LLT reads only it)
    H.setZero(nf, nf);
    H.selfadjointView<Eigen::Lower>().rankUpdate(Jl_in.transpose());
  } else {
    H = Jl_in.transpose() * Jl_in;
  }
  if (use_c) H += C_in;
  H.diagonal().array() += mu;
  Eigen::LLT<Mat> llt(H);
  if (llt.info() != Eigen::Success) return false;
  std::vector<int> row_of(p);
  const int q = ConstrainingRows(M_in, h_in, row_of.data());
  if (q <= 0) return false;
  Mat Mq(q, nf);
  Vec hq(q);
  for (int a = 0; a < q; ++a) {
    Mq.row(a) = M_in.row(row_of[a]);
    hq[a] = h_in[row_of[a]];
  }
  const MinimumNormSolver mm(Mq);
  const Vec dh = mm.Correction(hq);
  const Vec rl = rl_in;
  const Vec g = Jl_in.transpose() * (rl + Jl_in * dh);
  const Mat Y = llt.solve(Mq.transpose());  // H⁻¹ Mᵀ
  const Mat S = Mq * Y;
  const Vec Hg = llt.solve(g);
  const Vec MHg = Mq * Hg;
  Eigen::LDLT<Mat> ldlt(S);
  double smax = S.diagonal().cwiseAbs().maxCoeff();
  double smin = ldlt.vectorD().cwiseAbs().minCoeff();
  Step st;
  st.lambda = Eigen::VectorXd::Zero(p);
  if (ldlt.info() == Eigen::Success && smax > 0.0 && smin > 1e-10 * smax) {
    const Vec lq = -ldlt.solve(MHg);
    st.delta = dh - Hg - Y * lq;
    for (int a = 0; a < q; ++a) st.lambda[row_of[a]] = lq[a];
  } else {
    // Dependent rows: the system on the independent ones (S's block on them: no new products).
    const std::vector<int> kept = IndependentRows(S);
    const int nk = static_cast<int>(kept.size());
    if (nk == 0) return false;
    Mat Sk(nk, nk);
    Vec bk(nk);
    for (int a = 0; a < nk; ++a) {
      for (int b = 0; b < nk; ++b) Sk(a, b) = S(kept[a], kept[b]);
      bk[a] = MHg[kept[a]];
    }
    ldlt.compute(Sk);
    smax = Sk.diagonal().cwiseAbs().maxCoeff();
    smin = ldlt.vectorD().cwiseAbs().minCoeff();
    if (ldlt.info() != Eigen::Success || !(smax > 0.0) || !(smin > 1e-10 * smax)) return false;
    const Vec lk = -ldlt.solve(bk);
    st.delta = dh - Hg;
    for (int a = 0; a < nk; ++a) {
      st.delta -= Y.col(kept[a]) * lk[a];
      st.lambda[row_of[kept[a]]] = lk[a];
    }
  }
  st.projected_gradient = (g + mm.Correction(Mq * g)).cwiseAbs().maxCoeff();
  st.ok = st.delta.allFinite() && st.lambda.allFinite();
  if (!st.ok) return false;
  *out = std::move(st);
  return true;
}

// The arm path (n ≤ kSmall): the range-space step and the minimum-norm correction on the small
// dense kernels (solver/small_dense.h says why they are written out).
namespace small {

using small_dense::BackSolve;
using small_dense::Cholesky;
using small_dense::CholeskySolve;
using small_dense::Dot;
using small_dense::ForwardSolve;
using small_dense::Square;
static_assert(small_dense::kSmallDense == kSmall, "one size for the arm path");

// The Gram matrix of the q rows of A (n columns) plus ε I, ε = 1e-14 max(1, max diagonal)
// (as MinimumNormSolver), factored. False if a pivot vanished in rounding.
// *conditioned (if given): the smallest pivot is above 1e-10 of the largest (A of full row rank
// to rounding).
bool FactorRowGram(const Square& A, int q, int n, Square& G, bool* conditioned = nullptr) {
  double gmax = 1.0;
  for (int i = 0; i < q; ++i) {
    for (int j = 0; j <= i; ++j) G[i][j] = Dot(A[i], A[j], n);
    gmax = std::max(gmax, G[i][i]);
  }
  for (int i = 0; i < q; ++i) G[i][i] += 1e-14 * gmax;
  double dmin, dmax;
  const bool ok = Cholesky(G, q, &dmin, &dmax);
  if (conditioned) *conditioned = ok && dmin > 1e-10 * dmax;
  return ok;
}

// out = −Aᵀ (A Aᵀ + εI)⁻¹ b (A: q rows of n, G: FactorRowGram of A), b of size q.
void MinimumNorm(const Square& A, const Square& G, int q, int n, const double* b, double* out) {
  double t[kSmall];
  std::copy(b, b + q, t);
  CholeskySolve(G, q, t);
  std::fill(out, out + n, 0.0);
  for (int a = 0; a < q; ++a) {
    for (int i = 0; i < n; ++i) out[i] -= t[a] * A[a][i];
  }
}

// Rows of M as a row-major array.
void CopyRows(const Eigen::MatrixXd& M, const int* rows, int q, Square& A) {
  for (int a = 0; a < q; ++a) {
    for (int i = 0; i < M.cols(); ++i) A[a][i] = M(rows[a], i);
  }
}

// Writes a step of the small paths into *out's storage (no allocation once it has held a step
// of these sizes). False, leaving *out alone, if a value is not finite.
bool Emit(const double* delta, int nf, const double* lq, const int* rows, int q, int p,
          double projected_gradient, Step* out) {
  for (int i = 0; i < nf; ++i) {
    if (!std::isfinite(delta[i])) return false;
  }
  for (int a = 0; a < q; ++a) {
    if (!std::isfinite(lq[a])) return false;
  }
  if (out->delta.size() < nf) out->delta.resize(nf);  // grown only: the first nf entries count
  std::copy(delta, delta + nf, out->delta.data());
  out->lambda.setZero(p);
  for (int a = 0; a < q; ++a) out->lambda[rows[a]] = lq[a];
  out->projected_gradient = projected_gradient;
  out->ok = true;
  return true;
}

// g = J_lᵀ(r_l + J_l δ_h) on the small path (g and δ_h of nf entries): by the entries of a
// one-entry level (`one`, posture), else column by column (J_l is column-major; each entry of
// r_l + J_l δ_h summed in column order, as a row-by-row loop would).
void LevelGradient(const Eigen::MatrixXd& Jl, const OneEntryRows* one, const Eigen::VectorXd& rl,
                   const double* dh, double* g) {
  const int nf = static_cast<int>(Jl.cols()), ml = static_cast<int>(Jl.rows());
  double res[kSmall];
  for (int k = 0; k < ml; ++k) res[k] = rl[k];
  if (one && one->ok()) {
    for (int i = 0; i < nf; ++i) {
      if (one->row(i) >= 0) res[one->row(i)] += one->entry(i) * dh[i];
    }
    for (int i = 0; i < nf; ++i) g[i] = one->row(i) >= 0 ? one->entry(i) * res[one->row(i)] : 0.0;
    return;
  }
  for (int i = 0; i < nf; ++i) {
    const double* col = Jl.col(i).data();
    for (int k = 0; k < ml; ++k) res[k] += col[k] * dh[i];
  }
  for (int i = 0; i < nf; ++i) g[i] = Dot(Jl.col(i).data(), res, ml);
}

// Pivots of the transposed LU below this fraction of the largest: the rows are taken as
// dependent, and the rank-aware forms decide.
constexpr double kLuPivotRatio = 1e-8;

// From the transposed LU of a q × (q + 1) matrix A: its unit null vector z and the
// minimum-norm solution x = x_p − z (zᵀx_p) of A x = −b (b(a): entry a of b).
template <int Q, typename Entry>
void MinimumNormOneFree(const small_dense::TransposedLU& lu, Entry b, double* z, double* x) {
  const int q = Q > 0 ? Q : lu.q, n = q + 1;
  double nb[kSmall];
  for (int a = 0; a < q; ++a) nb[a] = -b(a);
  small_dense::NullVectorN<Q>(lu, z);
  small_dense::SolveRowsN<Q>(lu, nb, x);
  double zx = 0.0;
  for (int i = 0; i < n; ++i) zx += z[i] * x[i];
  for (int i = 0; i < n; ++i) x[i] -= zx * z[i];
}

// The minimum-norm correction −Mᵀ(MMᵀ)⁻¹h of a q × (q + 1) M of full row rank (to
// kLuPivotRatio) into out[0 … q]; false otherwise.
template <int Q>
bool OneFreeCorrectionN(const Eigen::MatrixXd& M, const Eigen::VectorXd& h, double* out) {
  small_dense::TransposedLU lu;
  auto row = [&](int r, int i) { return M(r, i); };
  if (!small_dense::FactorTransposedN<Q>(row, static_cast<int>(M.rows()), kLuPivotRatio, &lu)) {
    return false;
  }
  double z[kSmall];
  MinimumNormOneFree<Q>(lu, [&](int a) { return h[a]; }, z, out);
  return true;
}
bool OneFreeCorrection(const Eigen::MatrixXd& M, const Eigen::VectorXd& h, double* out) {
  switch (M.rows()) {
    case 5: return OneFreeCorrectionN<5>(M, h, out);
    case 6: return OneFreeCorrectionN<6>(M, h, out);
    case 7: return OneFreeCorrectionN<7>(M, h, out);
    default: return OneFreeCorrectionN<0>(M, h, out);
  }
}

// The step of RangeSpaceStep (below) when the held rows leave one free direction: q = n − 1
// independent rows (a 7-DOF arm under a 6-D pose goal, the commonest redundant case). With the
// transposed LU of Mq (small_dense::TransposedLU: no Gram matrix, no n × n factorisation), its
// unit null vector z, and
//   δ_h = x_p − z (zᵀx_p)  (Mq x_p = −h_q: the minimum-norm correction),
//   g = J_lᵀ(r_l + J_l δ_h),  Δ = δ_h − (zᵀg / zᵀHz) z,  Mqᵀλ = −(H (Δ − δ_h) + g),
// H = J_lᵀJ_l (+ C) + μI; the right-hand side of λ's system is orthogonal to z by the choice of
// the step, so it lies in the range of Mqᵀ. The projected gradient: |zᵀg| max|z|. False (the
// caller takes the general form) when zᵀHz ≤ 0 (H is then indefinite on the null space: the
// general form's retries would fail too) or Mq is not of full rank to kLuPivotRatio.
// A template on Q = q (0: q at run time; OneFreeDirectionStep below dispatches): at these
// sizes the loops' counters and branches cost about as much as their arithmetic.
// Measured (callgrind, ikopt bench --posture 1, 300 targets, instructions a solve), against the
// former form (a Cholesky of Mq Mqᵀ, seven triangular solves for the projector's columns):
// this form at run-time sizes iiwa14 203.9k -> 202.8k, Panda 298.6k -> 297.7k; as a template
// 193.5k and 287.0k; with the corrections on the same LU (OneFreeCorrection) and the
// constraining-row scan skipped when all p = n − 1 rows are of full rank, 190.8k and 283.6k.
template <int Q>
bool OneFreeDirectionStepN(const Eigen::MatrixXd& Jl, const OneEntryRows* one,
                           const Eigen::MatrixXd& C, bool use_c, const Eigen::VectorXd& rl,
                           const Eigen::VectorXd& h, const Eigen::MatrixXd& M, const int* rows,
                           int q_rt, int p, double mu, Step* out) {
  const int q = Q > 0 ? Q : q_rt, nf = q + 1, ml = static_cast<int>(Jl.rows());
  small_dense::TransposedLU lu;
  auto row = [&](int r, int i) { return M(rows[r], i); };
  if (!small_dense::FactorTransposedN<Q>(row, q, kLuPivotRatio, &lu)) return false;
  double z[kSmall], dh[kSmall], g[kSmall];
  MinimumNormOneFree<Q>(lu, [&](int a) { return h[rows[a]]; }, z, dh);
  LevelGradient(Jl, one, rl, dh, g);
  // Hz = J_lᵀ(J_l z) + μ z + C z, J_l as in LevelGradient.
  double jz[kSmall], hz[kSmall];
  if (one && one->ok()) {
    one->Times(z, jz);
    for (int i = 0; i < nf; ++i) {
      const int k = one->row(i);
      hz[i] = (k >= 0 ? one->entry(i) * jz[k] : 0.0) + mu * z[i];
    }
  } else {
    for (int k = 0; k < ml; ++k) jz[k] = 0.0;
    for (int i = 0; i < nf; ++i) {
      const double* col = Jl.col(i).data();
      for (int k = 0; k < ml; ++k) jz[k] += col[k] * z[i];
    }
    for (int i = 0; i < nf; ++i) hz[i] = Dot(Jl.col(i).data(), jz, ml) + mu * z[i];
  }
  if (use_c) {
    for (int i = 0; i < nf; ++i) {
      double v = hz[i];
      for (int j = 0; j < nf; ++j) v += C(i, j) * z[j];
      hz[i] = v;
    }
  }
  double zhz = 0.0, zg = 0.0;
  for (int i = 0; i < nf; ++i) {
    zhz += z[i] * hz[i];
    zg += z[i] * g[i];
  }
  if (!(zhz > 0.0)) return false;
  const double t = -zg / zhz;
  double delta[kSmall], rhs[kSmall], lq[kSmall];
  for (int i = 0; i < nf; ++i) {
    delta[i] = dh[i] + t * z[i];
    rhs[i] = -(t * hz[i] + g[i]);
  }
  small_dense::SolveColumnsN<Q>(lu, rhs, lq);
  double zmax = 0.0;
  for (int i = 0; i < nf; ++i) zmax = std::max(zmax, std::abs(z[i]));
  return Emit(delta, nf, lq, rows, q, p, std::abs(zg) * zmax, out);
}

bool OneFreeDirectionStep(const Eigen::MatrixXd& Jl, const OneEntryRows* one,
                          const Eigen::MatrixXd& C, bool use_c, const Eigen::VectorXd& rl,
                          const Eigen::VectorXd& h, const Eigen::MatrixXd& M, const int* rows,
                          int q, int p, double mu, Step* out) {
  switch (q) {
    case 5: return OneFreeDirectionStepN<5>(Jl, one, C, use_c, rl, h, M, rows, q, p, mu, out);
    case 6: return OneFreeDirectionStepN<6>(Jl, one, C, use_c, rl, h, M, rows, q, p, mu, out);
    case 7: return OneFreeDirectionStepN<7>(Jl, one, C, use_c, rl, h, M, rows, q, p, mu, out);
    default: return OneFreeDirectionStepN<0>(Jl, one, C, use_c, rl, h, M, rows, q, p, mu, out);
  }
}

// The range-space step of RangeSpaceStep (below) on n ≤ kSmall variables and p ≤ kSmall held
// rows, with the same results and the same refusals. An H that is not positive definite (the
// learnt curvature C is indefinite) is tried again as H + ρ MᵀM, ρ = 10², 10⁴, 10⁶ times
// max diag H / max diag MᵀM: on the null space of M, where the step lives, the added term is
// zero, so Δ and λ are the same (MΔ = 0 removes it from the step's conditions), and H + ρMᵀM
// is positive definite for ρ large enough when ZᵀHZ is. One free direction (q = n − 1): see
// OneFreeDirectionStep.
bool RangeSpaceStep(const Eigen::MatrixXd& Jl, const OneEntryRows* one, const Eigen::MatrixXd& C,
                    bool use_c, const Eigen::VectorXd& rl, const Eigen::VectorXd& h,
                    const Eigen::MatrixXd& M, double mu, Step* out) {
  const int nf = static_cast<int>(Jl.cols()), ml = static_cast<int>(Jl.rows());
  const int p = static_cast<int>(M.rows());
  int rows[kSmall];
  // p = n − 1 rows of full rank (the LU refuses a zero row): all of them constrain.
  if (p == nf - 1 && p > 0) {
    for (int a = 0; a < p; ++a) rows[a] = a;
    if (OneFreeDirectionStep(Jl, one, C, use_c, rl, h, M, rows, p, p, mu, out)) return true;
  }
  const int q = ConstrainingRows(M, h, rows);
  if (q <= 0) return false;
  if (q > nf) return false;  // more rows than variables: the rank-revealing form decides
  if (q == nf - 1 && q < p &&
      OneFreeDirectionStep(Jl, one, C, use_c, rl, h, M, rows, q, p, mu, out)) {
    return true;
  }
  Square Mq, LA, L, W, LS;
  CopyRows(M, rows, q, Mq);
  bool conditioned = false;
  if (!FactorRowGram(Mq, q, nf, LA, &conditioned)) return false;
  if (q == nf && !conditioned) return false;
  // δ_h = −Mqᵀ A⁻¹ h_q;  g = J_lᵀ(r_l + J_l δ_h).
  double hq[kSmall], dh[kSmall], g[kSmall];
  for (int a = 0; a < q; ++a) hq[a] = h[rows[a]];
  MinimumNorm(Mq, LA, q, nf, hq, dh);
  LevelGradient(Jl, one, rl, dh, g);
  if (q == nf) {
    // No freedom left (a variable at its bound took the free direction): the step is the
    // correction δ_h = −Mq⁻¹ h alone, and Mqᵀλ = −g, λ = −A⁻¹ Mq g (the null-space form's
    // answer when nz = 0, without its QR).
    double lq[kSmall];
    for (int a = 0; a < q; ++a) lq[a] = -Dot(Mq[a], g, nf);
    CholeskySolve(LA, q, lq);
    return Emit(dh, nf, lq, rows, q, p, 0.0, out);
  }
  // H = J_lᵀJ_l (+ C) + μI (+ ρ MᵀM), lower triangle; columns of J_l and M are contiguous.
  double H0[kSmall][kSmall];
  double hmax = 0.0, mmax = 0.0;
  for (int i = 0; i < nf; ++i) {
    for (int j = 0; j <= i; ++j) {
      H0[i][j] = Dot(Jl.col(i).data(), Jl.col(j).data(), ml) + (use_c ? C(i, j) : 0.0);
    }
    H0[i][i] += mu;
    hmax = std::max(hmax, std::abs(H0[i][i]));
    mmax = std::max(mmax, M.col(i).squaredNorm());
  }
  double dmin, dmax;
  bool factored = false;
  for (int attempt = 0; attempt < 4 && !factored; ++attempt) {
    const double rho = attempt == 0 ? 0.0 : std::pow(100.0, attempt) * hmax / mmax;
    if (attempt > 0 && !(std::isfinite(rho) && rho > 0.0)) break;
    for (int i = 0; i < nf; ++i) {
      for (int j = 0; j <= i; ++j) {
        L[i][j] = H0[i][j];
        if (rho > 0.0) L[i][j] += rho * Dot(M.col(i).data(), M.col(j).data(), p);
      }
    }
    factored = Cholesky(L, nf, &dmin, &dmax);
  }
  if (!factored) return false;
  // W = L⁻¹ Mqᵀ (row a of W here: column a, L⁻¹ of row a of Mq);  S = Wᵀ W = Mq H⁻¹ Mqᵀ.
  for (int a = 0; a < q; ++a) {
    std::copy(Mq[a], Mq[a] + nf, W[a]);
    ForwardSolve(L, nf, W[a]);
  }
  double smax = 0.0;
  for (int a = 0; a < q; ++a) {
    for (int b = 0; b <= a; ++b) LS[a][b] = Dot(W[a], W[b], nf);
    smax = std::max(smax, LS[a][a]);
  }
  if (!Cholesky(LS, q, &dmin, &dmax) || !(dmin > 1e-10 * smax)) return false;
  // u = L⁻¹ g;  λ = −S⁻¹ Wᵀ u;  Δ = δ_h − L⁻ᵀ(u + W λ).
  double u[kSmall], lq[kSmall], z[kSmall];
  std::copy(g, g + nf, u);
  ForwardSolve(L, nf, u);
  for (int a = 0; a < q; ++a) lq[a] = Dot(W[a], u, nf);
  CholeskySolve(LS, q, lq);
  std::copy(u, u + nf, z);
  for (int a = 0; a < q; ++a) {
    lq[a] = -lq[a];
    for (int i = 0; i < nf; ++i) z[i] += lq[a] * W[a][i];
  }
  BackSolve(L, nf, z);
  double delta[kSmall];
  for (int i = 0; i < nf; ++i) delta[i] = dh[i] - z[i];
  // The gradient projected on the null space of Mq: g − Mqᵀ A⁻¹ Mq g.
  double mg[kSmall], pg[kSmall];
  for (int a = 0; a < q; ++a) mg[a] = Dot(Mq[a], g, nf);
  MinimumNorm(Mq, LA, q, nf, mg, pg);
  double pg_max = 0.0;
  for (int i = 0; i < nf; ++i) pg_max = std::max(pg_max, std::abs(g[i] + pg[i]));
  return Emit(delta, nf, lq, rows, q, p, pg_max, out);
}

}  // namespace small

// *out = −Mᵀ(MMᵀ + εI)⁻¹ h, ε = 1e-14 max(1, max diag MMᵀ): on arms by the small kernels, into
// the first n entries of *out, which is only grown (n − 1 rows of full rank: the transposed LU,
// without ε; otherwise a Cholesky of the Gram matrix; should a pivot vanish in rounding, the
// pivoting LDLT below takes over, with *out of size n).
void Correction(const Eigen::MatrixXd& M, const Eigen::VectorXd& h, Eigen::VectorXd* out) {
  const int q = static_cast<int>(M.rows()), n = static_cast<int>(M.cols());
  if (q <= kSmall && n <= kSmall) {
    if (out->size() < n) out->resize(n);  // grown only: the first n entries count
    if (q == 0) {
      out->head(n).setZero();
      return;
    }
    if (q == n - 1 && small::OneFreeCorrection(M, h, out->data())) return;
    int rows[kSmall];
    for (int a = 0; a < q; ++a) rows[a] = a;
    small::Square A, G;
    small::CopyRows(M, rows, q, A);
    if (small::FactorRowGram(A, q, n, G)) {
      small::MinimumNorm(A, G, q, n, h.data(), out->data());
      return;
    }
  }
  *out = MinimumNormSolver(M).Correction(h);
}

// The columns F of A into *out (resized only when its shape differs).
void ColumnsInto(const Eigen::MatrixXd& A, const std::vector<int>& F, Eigen::MatrixXd* out) {
  out->resize(A.rows(), static_cast<Eigen::Index>(F.size()));
  for (size_t a = 0; a < F.size(); ++a) out->col(a) = A.col(F[a]);
}

// *range_space: whether the dense range-space form may be tried on a big problem (it is
// switched off for the rest of a refinement the first time it fails, so a problem it does not
// suit pays once; on arms a failed try costs little and is made every time).
// Into *st, reusing its storage: the arm path's range-space step fills it without allocating,
// the other forms assign their result.
void LevelStep(const Eigen::MatrixXd& Jl, const OneEntryRows* one, const Eigen::MatrixXd& C,
               bool use_c,
               const Eigen::VectorXd& rl, const Eigen::VectorXd& h, const Eigen::MatrixXd& M,
               double mu, bool* range_space, Step* st) {
  Step& out = *st;
  const int nf = static_cast<int>(Jl.cols());
  const int p = static_cast<int>(M.rows());
  Eigen::VectorXd d;
  std::vector<int> row_of;
  if (!use_c && nf >= kRangeSpaceMinVariables && DiagonalNormalMatrix(Jl, one, &d, &row_of)) {
    const Eigen::VectorXd hinv = (d.array() + mu).inverse().matrix();
    // G = M Mᵀ and S = M H⁻¹ Mᵀ, lower triangles (the LDLTs read only them).
    Eigen::MatrixXd G, S;
    SparseGrams(M, hinv, &G, &S);
    // One factorisation of M Mᵀ (+ εI, as MinimumNormSolver) serves the correction
    // δ_h = −Mᵀ(MMᵀ)⁻¹h and the projection g − Mᵀ(MMᵀ)⁻¹M g.
    Eigen::LDLT<Eigen::MatrixXd> mm;
    Eigen::VectorXd dh = Eigen::VectorXd::Zero(nf);
    if (p > 0) {
      G.diagonal().array() += 1e-14 * std::max(1.0, G.diagonal().maxCoeff());
      mm.compute(G);
      dh = -(M.transpose() * mm.solve(h));
    }
    // g = J_lᵀ(r_l + J_l δ_h) on the one entry of each column: the dense products' sums of one
    // non-zero term (0.0 + … as they start from zero, so that −0 becomes +0 as there).
    Eigen::VectorXd g(nf);
    for (int j = 0; j < nf; ++j) {
      const int i = row_of[j];
      if (i < 0) {
        g[j] = 0.0;
        continue;
      }
      const double a = Jl(i, j);
      const double v = rl[i] + (0.0 + a * dh[j]);
      g[j] = 0.0 + a * v;
    }
    out.projected_gradient = p > 0 ? (g - M.transpose() * mm.solve(M * g)).cwiseAbs().maxCoeff()
                                   : g.cwiseAbs().maxCoeff();
    if (p > 0) {
      S.diagonal().array() += 1e-14 * std::max(1e-300, S.diagonal().cwiseAbs().maxCoeff());
      Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
      out.lambda = -ldlt.solve(M * hinv.cwiseProduct(g));
      out.delta = dh - hinv.cwiseProduct(g + M.transpose() * out.lambda);
    } else {
      out.lambda.resize(0);
      out.delta = -hinv.cwiseProduct(g);
    }
    out.ok = out.delta.allFinite() && out.lambda.allFinite();
    return;
  }
  static_assert(kSmall < kRangeSpaceMinVariables, "arms never take the diagonal form");
  if (!use_c && nf >= kRangeSpaceMinVariables) {
    std::vector<int> dense;
    if (DiagonalPlusFewRows(Jl, &d, &dense) &&
        DiagonalPlusLowRankStep(Jl, d, dense, rl, h, M, mu, st)) {
      return;
    }
  }
  if (nf <= kSmall && p <= kSmall && Jl.rows() <= kSmall) {
    if (p > 0 && small::RangeSpaceStep(Jl, one, C, use_c, rl, h, M, mu, st)) return;
    out = NullSpaceStep<kSmall>(Jl, C, use_c, rl, h, M, mu);
    return;
  }
  if (*range_space && p > 0 && p < nf) {
    if (RangeSpaceStep(Jl, C, use_c, rl, h, M, mu, st)) return;
    *range_space = false;
  }
  out = NullSpaceStep<Eigen::Dynamic>(Jl, C, use_c, rl, h, M, mu);
}

}  // namespace

// Everything a refinement works on, kept between calls (RefineLevels below binds its names).
struct RefinementWorkspace::Scratch {
  Eigen::VectorXd r, x, r_try, x_try, xc, dc, delta, lambda_full, d, dd, Jd, JtJd, gL_old, gL_new,
      y, v, Cd, rl, g_all, unscaled, hard, drift, x_lin;
  Eigen::MatrixXd J, J_try, Mc, M, Jl, Jl_all, C, C_free;
  std::vector<double> ref_norm;
  std::vector<char> ref_met;
  std::vector<int> F, keep, Fc;  // free sets
  HeldRows rows, at_try;
  OneEntryRows one;  // J_l's entries when it has one per row and column
  Step st;
};

RefinementWorkspace::RefinementWorkspace() : s_(std::make_unique<Scratch>()) {}
RefinementWorkspace::~RefinementWorkspace() = default;
RefinementWorkspace::RefinementWorkspace(RefinementWorkspace&&) noexcept = default;
RefinementWorkspace& RefinementWorkspace::operator=(RefinementWorkspace&&) noexcept = default;

LevelRefinement RefineLevels(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                             const LocalBudget& budget) {
  RefinementWorkspace ws;
  LevelRefinement out;
  RefineLevels(ev, x0, budget, &ws, &out);
  return out;
}

void RefineLevels(ProblemEvaluator& ev, const Eigen::VectorXd& x0, const LocalBudget& budget,
                  RefinementWorkspace* ws, LevelRefinement* out_ptr) {
  RefinementWorkspace::Scratch& ss = *ws->s_;
  LevelRefinement& out = *out_ptr;
  const int L = ev.num_levels();
  bool range_space = true;  // LevelStep: the dense range-space form until it fails once
  out.x = x0;
  out.iterations.assign(L, 0);
  out.stationary.assign(L, true);
  out.time_up = false;
  out.numerical = false;
  const SolverOptions& opt = ev.options();
  const Eigen::VectorXd& lo = ev.lower();
  const Eigen::VectorXd& hi = ev.upper();
  const int k = ev.num_variables();
  const auto& lin = ev.problem().linear_constraints();

  // Reference of the held levels: their state at the level-0 answer, before any refinement,
  // so that refining level l cannot drift the levels above over many small steps.
  ev.set_active_levels(L);
  Eigen::VectorXd& r = ss.r;
  Eigen::MatrixXd& J = ss.J;
  if (!ev.Evaluate(out.x, &r, &J)) {
    out.numerical = true;
    return;
  }
  std::vector<double>& ref_norm = ss.ref_norm;
  std::vector<char>& ref_met = ss.ref_met;
  ref_norm.assign(L, 0.0);
  ref_met.assign(L, 0);
  for (int j = 0; j < L; ++j) {
    ref_norm[j] = LevelNorm(ev, r, j);
    ref_met[j] = ev.level_has_goals(j) && ev.LevelGoalsMet(r, j);
  }
  double hard_ref = 0.0;
  if (ev.num_hard_residuals() > 0) {
    if (ev.EvaluateHard(out.x, &ss.hard, nullptr)) hard_ref = ss.hard.norm();
  }
  const double lin_ref =
      lin.empty() ? opt.constraint_tolerance
                  : std::max(opt.constraint_tolerance, lin.MaxViolation(ev.Full(out.x)));

  // Level j of rt grew beyond its reference by more than kHeldRelative / kHeldAbsolute.
  auto grew = [&](const Eigen::VectorXd& rt, int j) {
    return LevelNorm(ev, rt, j) > ref_norm[j] * (1.0 + kHeldRelative) + kHeldAbsolute;
  };
  // A level whose goals are met stays held while they stay within tolerance (the corrections
  // of the next steps and the final restoration bring it back to its residual); other levels
  // must not grow.
  auto held = [&](const Eigen::VectorXd& rt, const Eigen::VectorXd& xt, int level) {
    for (int j = 0; j < level; ++j) {
      if (ref_met[j] ? !ev.LevelGoalsMet(rt, j) : grew(rt, j)) return false;
    }
    if (ev.num_hard_residuals() > 0) {
      if (!ev.EvaluateHard(xt, &ss.hard, nullptr)) return false;
      if (ss.hard.norm() > hard_ref * (1.0 + kHeldRelative) + kHeldAbsolute) return false;
    }
    if (!lin.empty() && lin.MaxViolation(ev.Full(xt)) > lin_ref) return false;
    return true;
  };
  auto clamp = [&](Eigen::VectorXd* x) { *x = x->cwiseMax(lo).cwiseMin(hi); };

  for (int l = 1; l < L; ++l) {
    ev.set_active_levels(l + 1);
    const int b0 = ev.level_begin(l), ml = ev.level_begin(l + 1) - b0;
    HeldRows& rows = ss.rows;
    HeldRows& at_try = ss.at_try;
    rows.Reset(ev, l);
    at_try.Reset(ev, l);
    std::vector<int>& F = ss.F;  // free sets
    std::vector<int>& keep = ss.keep;
    std::vector<int>& Fc = ss.Fc;
    F.reserve(k);
    keep.reserve(k);
    Fc.reserve(k);
    // Work vectors and matrices of the iterations below, from the workspace: sized on first
    // use and reused, so that a refinement on an arm allocates nothing in steady state.
    Eigen::VectorXd &x = ss.x, &r_try = ss.r_try, &x_try = ss.x_try, &xc = ss.xc, &dc = ss.dc,
                    &delta = ss.delta, &lambda_full = ss.lambda_full, &d = ss.d, &dd = ss.dd,
                    &Jd = ss.Jd, &JtJd = ss.JtJd, &gL_old = ss.gL_old, &gL_new = ss.gL_new, &y = ss.y, &v = ss.v,
                    &Cd = ss.Cd, &rl = ss.rl, &g_all = ss.g_all;
    Eigen::MatrixXd &J_try = ss.J_try, &Mc = ss.Mc, &M = ss.M, &Jl = ss.Jl, &Jl_all = ss.Jl_all;
    Step& st = ss.st;
    OneEntryRows& one = ss.one;
    x = out.x;
    bool have_multipliers = false;  // lambda_full holds this level's last step's
    // *xc = x moved by the Gauss–Newton correction of the held rows built at x, on the
    // variables strictly inside their bounds, then clamped.
    auto corrected = [&](const Eigen::VectorXd& xv, const HeldRows& at, Eigen::VectorXd* xcv) {
      Fc.clear();
      for (int i = 0; i < k; ++i) {
        if (xv[i] > lo[i] && xv[i] < hi[i]) Fc.push_back(i);
      }
      if (static_cast<int>(Fc.size()) == k) {  // every variable inside its bounds
        Correction(at.M(), at.h(), &dc);
      } else {
        ColumnsInto(at.M(), Fc, &Mc);
        Correction(Mc, at.h(), &dc);
      }
      *xcv = xv;
      for (size_t a = 0; a < Fc.size(); ++a) (*xcv)[Fc[a]] += dc[a];
      clamp(xcv);
    };
    // (r, J) at x over levels ≤ l. With two levels the evaluation of the references (all
    // levels, at out.x) is exactly that.
    const bool fresh = L == 2;
    if ((!fresh && !ev.Evaluate(x, &r, &J)) || !rows.Build(x, r, J)) {
      out.numerical = true;
      break;
    }
    if (ml == 0 || k == 0) continue;
    // The level's rows scaled by a power of two that brings their largest column norm near 1:
    // every test below is then the same for any common weight of the level (weights matter
    // only inside a level), and the scaling itself rounds nothing.
    double scale = 1.0;
    {
      double md = 0.0;
      for (int a = 0; a < k; ++a) md = std::max(md, J.col(a).segment(b0, ml).squaredNorm());
      if (md > 0.0 && std::isfinite(md)) {
        scale = std::ldexp(1.0, -static_cast<int>(std::lround(0.5 * std::log2(md))));
      }
    }
    auto apply_scale = [&](Eigen::VectorXd* rv, Eigen::MatrixXd* Jv) {
      if (scale == 1.0) return;
      rv->segment(b0, ml) *= scale;
      Jv->middleRows(b0, ml) *= scale;
    };
    auto evaluate = [&](const Eigen::VectorXd& xv, Eigen::VectorXd* rv, Eigen::MatrixXd* Jv) {
      if (!ev.Evaluate(xv, rv, Jv)) return false;
      apply_scale(rv, Jv);
      return true;
    };
    Eigen::VectorXd& unscaled = ss.unscaled;
    auto level_met = [&](const Eigen::VectorXd& rv) {  // the goal tolerances, on true residuals
      unscaled = rv;
      unscaled.segment(b0, ml) /= scale;
      return ev.LevelGoalsMet(unscaled, l);
    };
    apply_scale(&r, &J);
    // The level's rows at x (J_l, r_l, its one-entry form, g = J_lᵀ r_l): read here and again
    // only where x moves (an accepted step), not in every iteration.
    auto level_rows_at_x = [&]() {
      RowsInto(J, b0, ml, &Jl_all);
      rl = r.segment(b0, ml);
      one.FromColumns(Jl_all, ev.level_row_columns(l));
      LevelTransposeTimes(Jl_all, &one, rl, &g_all);
    };
    level_rows_at_x();
    double cost = 0.5 * r.segment(b0, ml).squaredNorm();
    double mu = -1.0, nu = 2.0, pg_first = -1.0, mu_level = 0.0;
    // Curvature the Gauss–Newton matrix J_lᵀJ_l misses (the held rows' curvature times their
    // multipliers, and the level's own second derivatives), learnt from the steps by a
    // symmetric rank-one secant update (a structured quasi-Newton method; without it the
    // iterations converge only linearly).
    Eigen::MatrixXd& C = ss.C;
    C.setZero(k, k);
    // lambda_full (above): multipliers of the last step, on the held rows
    bool c_used = false;          // C holds an update
    // The last accepted trial's drift (its point less the linear step x + Δ) and |Δ|² of that
    // step (0: none yet).
    Eigen::VectorXd &drift = ss.drift, &x_lin = ss.x_lin;
    double drift_sq = 0.0;
    bool stationary = false;
    int it = 0;
    for (; it < opt.max_refine_iterations; ++it) {
      // Not before the first step (as in the LM's loop): it follows the attempt at once, its
      // cost is bounded (one step and its corrections), and a clock read costs ~22 ns.
      if (it > 0 && budget.TimeUp()) {
        out.time_up = true;
        break;
      }
      if (ev.level_has_goals(l) && level_met(r)) {
        stationary = true;
        break;
      }
      // Free set: everything, less the variables at a bound that the step pushes out of it.
      F.resize(k);
      for (int i = 0; i < k; ++i) F[i] = i;
      bool ok = false;
      double pg = 0.0;
      for (int pass = 0; pass < 4; ++pass) {
        const bool all_free = static_cast<int>(F.size()) == k;
        if (!all_free) {
          ColumnsInto(rows.M(), F, &M);
          ColumnsInto(Jl_all, F, &Jl);
        }
        const Eigen::MatrixXd& Mf = all_free ? rows.M() : M;
        const Eigen::MatrixXd& Jf = all_free ? Jl_all : Jl;
        if (mu < 0.0) {
          double md = 0.0;
          for (int a = 0; a < Jf.cols(); ++a) md = std::max(md, Jf.col(a).squaredNorm());
          mu = 1e-3 * std::max(md, 1e-300);
          mu_level = std::max(md, 1e-300);
        }
        const Eigen::MatrixXd* Cf = &C;  // the learnt curvature on the free set
        if (!all_free && c_used) {
          BlockInto(C, F, &ss.C_free);
          Cf = &ss.C_free;
        }
        const OneEntryRows* one_f = all_free ? &one : nullptr;
        LevelStep(Jf, one_f, *Cf, c_used, rl, rows.h(), Mf, mu, &range_space, &st);
        if (!st.ok && c_used) {  // the learnt curvature is not positive here: forget it
          C.setZero();
          c_used = false;
          LevelStep(Jf, one_f, C, false, rl, rows.h(), Mf, mu, &range_space, &st);
        }
        ok = st.ok;
        if (!ok) break;
        if (delta.size() < st.delta.size()) delta.resize(st.delta.size());  // grown only
        delta.head(st.delta.size()) = st.delta;
        lambda_full = st.lambda;
        have_multipliers = true;
        pg = st.projected_gradient;
        keep.clear();
        for (size_t a = 0; a < F.size(); ++a) {
          const int i = F[a];
          const bool out_lo = x[i] <= lo[i] && delta[a] < 0.0;
          const bool out_hi = x[i] >= hi[i] && delta[a] > 0.0;
          if (!out_lo && !out_hi) keep.push_back(i);
        }
        if (keep.size() == F.size()) break;
        F.swap(keep);
        if (F.empty()) {
          ok = false;
          break;
        }
      }
      if (!ok) {
        if (F.empty()) {
          stationary = true;
          break;
        }
        mu *= nu;
        nu *= 2.0;
        continue;
      }
      // Stationarity: the level's gradient projected on the held rows' null space (free set).
      if (pg_first < 0.0) pg_first = pg;
      if (pg <= std::max(opt.gradient_tolerance, kStationary * pg_first)) {
        stationary = true;
        break;
      }
      x_try = x;
      bool clamped = false;  // the bounds cut the step
      double step_sq = 0.0;
      for (size_t a = 0; a < F.size(); ++a) {
        double& xi = x_try[F[a]];
        xi += delta[a];
        step_sq += delta[a] * delta[a];
        clamped = clamped || xi < lo[F[a]] || xi > hi[F[a]];
      }
      // The trial also moves by the drift the last accepted step needed, scaled by the square of
      // the step's length against that step's: the corrections bring a step back onto the held
      // rows' solution set by about ½ s² of its curvature along the step, and consecutive steps
      // run along nearly the same free direction (one, on a 7-DOF arm under a pose). The
      // trials then land closer to the set and need fewer corrections. Measured (callgrind,
      // ikopt bench --posture 1, 300 targets): iiwa14 174.0k -> 169.8k instructions a solve,
      // Panda 274.6k -> 266.3k, UR5e 153.0k -> 152.7k.
      x_lin = x_try;
      if (drift_sq > 0.0) x_try += (step_sq / drift_sq) * drift;
      clamp(&x_try);
      d = x_try - x;
      if (d.norm() <= opt.step_tolerance * (x.norm() + opt.step_tolerance)) {
        stationary = true;
        break;
      }
      // A step predicted to lower the level by less than kPredictedGain of its cost is not
      // worth an evaluation: the level is stationary to that precision (the steps before it
      // converge superlinearly, so the answer is within about that step of the minimiser).
      // Measured (callgrind, ikopt bench --posture 1, 300 targets): 1e-8 against the former
      // 1e-14 saves 2-3 % of the instructions on Panda and iiwa14; the posture costs change by
      // less than 1e-6 relative.
      // The prediction is that of the model the step minimises, with the learnt curvature: the
      // Gauss–Newton part alone predicts a loss for a step that gains where the held rows'
      // solution set curves so that the level's cost along it is concave. And a step the bounds
      // cut is not that model's minimiser, so its predicted loss says nothing of stationarity (a
      // learnt curvature near zero along the free direction gives a step of radians, clamped,
      // predicted to lose): the next step is damped instead (shorter steps predict less; the
      // iteration limit bounds it in any case). Measured on 150 random targets each (tests/priorities_test.cc, Stationary):
      // with the Gauss–Newton prediction and a stop on clamped steps, the posture's gradient
      // along the pose's null space was left at up to 0.33 (Panda) and 0.26 (iiwa14) of its
      // norm; with the learnt curvature alone, one iiwa14 answer at 0.06; with both, at most
      // 1e-2 away from singular configurations of the pose. The price: callgrind
      // (ikopt bench --posture 1, 300 targets) iiwa14 196.0k -> 205.7k instructions a solve,
      // Panda 284.0k -> 301.3k, the steps that the early stops had skipped.
      LevelTimes(Jl_all, &one, d, &Jd);
      double pred_d = -(g_all.dot(d) + 0.5 * Jd.squaredNorm());
      if (c_used) {
        Cd.noalias() = C * d;
        pred_d -= 0.5 * d.dot(Cd);
      }
      if (pred_d <= kPredictedGain * cost) {
        if (!clamped || pred_d >= -kPredictedGain * cost) {
          stationary = true;
          break;
        }
        mu = std::max(mu * nu, mu_level);
        nu *= 2.0;
        continue;
      }
      if (!evaluate(x_try, &r_try, &J_try)) {
        mu *= nu;
        nu *= 2.0;
        continue;
      }
      bool is_held = held(r_try, x_try, l);
      double h_prev = -1.0;
      for (int c = 0; c < kMaxCorrections && !is_held; ++c) {
        // Second-order correction from the trial point, on its non-bound variables.
        if (!at_try.Build(x_try, r_try, J_try)) break;
        const double h_now = at_try.h().norm();
        // Correct on only while Newton's method converges: past the first kCorrections each
        // correction must at least quarter the held rows, and any must at least halve them (a
        // correction that stalls, e.g. against a bound, will not hold the levels above).
        if (c > 0 && !(h_now <= (c >= kCorrections ? 0.25 : 0.5) * h_prev)) break;
        h_prev = h_now;
        corrected(x_try, at_try, &xc);
        if (!evaluate(xc, &r_try, &J_try)) break;
        x_try.swap(xc);
        is_held = held(r_try, x_try, l);
      }
      const double cost_try = 0.5 * r_try.segment(b0, ml).squaredNorm();
      dd = x_try - x;
      LevelTimes(Jl_all, &one, dd, &Jd);
      const double pred = -(g_all.dot(dd) + 0.5 * Jd.squaredNorm());
      if (is_held && r_try.allFinite() && cost_try < cost) {
        const double rho = pred > 0.0 ? (cost - cost_try) / pred : 0.0;
        const bool tiny = cost - cost_try <= 1e-12 * cost;
        // Lagrangian gradient g_L = J_lᵀ r_l + Mᵀ λ at x (λ from this step's KKT system).
        const int p_old = static_cast<int>(rows.h().size());
        gL_old = g_all;
        const bool have_lambda = have_multipliers && lambda_full.size() == p_old;
        if (have_lambda && p_old > 0) {
          // λ lives on the free columns' rows, which are all held rows: Mᵀλ over all columns.
          AddTransposeTimes(rows.M(), lambda_full, &gL_old);
        }
        drift = x_try - x_lin;
        drift_sq = step_sq;
        x.swap(x_try);
        r.swap(r_try);
        J.swap(J_try);
        cost = cost_try;
        if (!rows.Build(x, r, J)) {
          out.numerical = true;
          break;
        }
        level_rows_at_x();
        if (have_lambda && k < kRangeSpaceMinVariables &&
            static_cast<int>(rows.h().size()) == p_old) {
          gL_new = g_all;  // J_lᵀ r_l at the new x
          if (p_old > 0) AddTransposeTimes(rows.M(), lambda_full, &gL_new);
          y = gL_new - gL_old;
          LevelTimes(Jl_all, &one, dd, &Jd);
          LevelTransposeTimes(Jl_all, &one, Jd, &JtJd);
          SymmetricTimes(C, dd, &Cd);  // C is symmetric to the bit (its update below)
          v = y;
          v -= JtJd;
          v -= Cd;
          const double vs = v.dot(dd);
          if (std::abs(vs) > 1e-8 * v.norm() * dd.norm() && std::isfinite(vs)) {
            // C += v vᵀ / vs, without a temporary; one division, not k² (~5 cycles each), and
            // (v_i v_j) · (1 / vs) keeps C symmetric to the bit.
            const double inv_vs = 1.0 / vs;
            for (int j = 0; j < k; ++j) {
              for (int i = 0; i < k; ++i) C(i, j) += (v[i] * v[j]) * inv_vs;
            }
            c_used = true;
          }
        }
        const double t = 2.0 * std::min(1.0, std::max(0.0, rho)) - 1.0;
        mu *= std::max(1.0 / 3.0, 1.0 - t * t * t);
        nu = 2.0;
        if (tiny) {
          stationary = true;
          ++it;
          break;
        }
      } else {
        mu *= nu;
        nu *= 2.0;
        // A trial the corrections could not bring back onto the levels above was too long:
        // damp at least to the level's own curvature scale, which roughly halves the step
        // (doubling from μ₀ = 1e-3 of it would take ten rejections, each of a trial and its
        // corrections).
        if (!is_held) mu = std::max(mu, mu_level);
        if (mu > 1e12 * std::max(1.0, Jl_all.cwiseAbs2().colwise().sum().maxCoeff())) {
          stationary = true;  // no step of the level keeps the levels above: it is done
          ++it;
          break;
        }
      }
    }
    // Restoration: Gauss–Newton corrections of the held rows alone while they halve (they were
    // allowed to drift within the tolerances of met levels), so that the levels above end as
    // exact as the level-0 attempt left them, or better.
    auto drifted = [&](const Eigen::VectorXd& rt) {
      for (int j = 0; j < l; ++j) {
        if (grew(rt, j)) return true;
      }
      return false;
    };
    for (int c = 0; c < 3 && !out.numerical && drifted(r); ++c) {
      const double hn = rows.h().norm();
      corrected(x, rows, &xc);
      if (!evaluate(xc, &r_try, &J_try)) break;
      if (!at_try.Build(xc, r_try, J_try) || !(at_try.h().norm() < 0.5 * hn)) break;
      if (!lin.empty() && lin.MaxViolation(ev.Full(xc)) > lin_ref) break;
      x.swap(xc);
      r.swap(r_try);
      J.swap(J_try);
      if (!rows.Build(x, r, J)) out.numerical = true;
    }
    out.iterations[l] = it;
    out.stationary[l] = stationary;
    out.x = x;
    // Level l is held from now on, at what its refinement reached.
    ref_norm[l] = r.segment(b0, ml).norm() / scale;
    ref_met[l] = ev.level_has_goals(l) && level_met(r);
    if (out.numerical || out.time_up) break;
  }
  ev.set_active_levels(L);
}

}  // namespace ikopt
