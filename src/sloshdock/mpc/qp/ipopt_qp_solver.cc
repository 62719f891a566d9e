#include "sloshdock/mpc/qp/ipopt_qp_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include "sloshdock/common/error.h"

namespace sloshdock::mpc {
namespace internal {

// Ipopt's "no bound" value: anything beyond +-1e19 (nlp_{lower,upper}_bound_inf) is infinite.
constexpr double kIpoptInfinity = 1e20;

double ToIpoptBound(double bound) {
  if (bound >= kIpoptInfinity) return kIpoptInfinity;
  if (bound <= -kIpoptInfinity) return -kIpoptInfinity;
  return bound;
}

// A general sparse QP in Ipopt's form,
//   minimise 1/2 v' H v + c' v  subject to  g_l <= J v <= g_u,  v_l <= v <= v_u,
// with H given by its lower triangle (row >= col) as triplets and J as triplets, plus the
// starting point handed to Ipopt and the point Ipopt returns.
struct SparseQp {
  int n = 0;
  int m = 0;
  std::vector<int> h_row, h_col;
  std::vector<double> h_val;
  std::vector<double> c;
  std::vector<int> j_row, j_col;
  std::vector<double> j_val;
  std::vector<double> v_l, v_u, g_l, g_u;
  // Starting point (z and lambda are read only by warm starts).
  std::vector<double> v0, z_l0, z_u0, lambda0;
  // Ipopt's final point; `finalized` says whether Ipopt reported one.
  std::vector<double> v, z_l, z_u, lambda;
  bool finalized = false;

  // A copy of the final point, to fall back on.
  struct Point {
    std::vector<double> v, z_l, z_u, lambda;
  };
  Point Final() const { return {v, z_l, z_u, lambda}; }
  void Restore(const Point& p) {
    v = p.v, z_l = p.z_l, z_u = p.z_u, lambda = p.lambda;
    finalized = true;
  }

  // Empties every array but keeps the capacity, so that rebuilding allocates nothing.
  void Clear() {
    n = m = 0;
    for (auto* a : {&h_row, &h_col, &j_row, &j_col}) a->clear();
    for (auto* a : {&h_val, &c, &j_val, &v_l, &v_u, &g_l, &g_u}) a->clear();
  }
};

// The TNLP view of a SparseQp: every callback copies or multiplies stored arrays.
class QpTnlp final : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;

  explicit QpTnlp(SparseQp* qp) : qp_(qp) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = qp_->n;
    m = qp_->m;
    nnz_jac_g = static_cast<Index>(qp_->j_row.size());
    nnz_h_lag = static_cast<Index>(qp_->h_row.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    std::copy_n(qp_->v_l.data(), n, x_l);
    std::copy_n(qp_->v_u.data(), n, x_u);
    std::copy_n(qp_->g_l.data(), m, g_l);
    std::copy_n(qp_->g_u.data(), m, g_u);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                          Number* z_U, Index m, bool init_lambda, Number* lambda) override {
    if (init_x) std::copy_n(qp_->v0.data(), n, x);
    if (init_z) {
      std::copy_n(qp_->z_l0.data(), n, z_L);
      std::copy_n(qp_->z_u0.data(), n, z_U);
    }
    if (init_lambda) std::copy_n(qp_->lambda0.data(), m, lambda);
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    double f = 0.0;
    for (Index i = 0; i < n; ++i) f += qp_->c[i] * x[i];
    for (std::size_t e = 0; e < qp_->h_row.size(); ++e) {
      const int r = qp_->h_row[e], c = qp_->h_col[e];
      f += (r == c ? 0.5 : 1.0) * qp_->h_val[e] * x[r] * x[c];
    }
    obj_value = f;
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    std::copy_n(qp_->c.data(), n, grad_f);
    for (std::size_t e = 0; e < qp_->h_row.size(); ++e) {
      const int r = qp_->h_row[e], c = qp_->h_col[e];
      grad_f[r] += qp_->h_val[e] * x[c];
      if (r != c) grad_f[c] += qp_->h_val[e] * x[r];
    }
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    std::fill_n(g, m, 0.0);
    for (std::size_t e = 0; e < qp_->j_row.size(); ++e) {
      g[qp_->j_row[e]] += qp_->j_val[e] * x[qp_->j_col[e]];
    }
    return true;
  }

  bool eval_jac_g(Index, const Number*, bool, Index, Index nele_jac, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      std::copy_n(qp_->j_row.data(), nele_jac, iRow);
      std::copy_n(qp_->j_col.data(), nele_jac, jCol);
    } else {
      std::copy_n(qp_->j_val.data(), nele_jac, values);
    }
    return true;
  }

  // The constraints are linear: the Hessian of the Lagrangian is obj_factor * H.
  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number*, bool,
              Index nele_hess, Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      std::copy_n(qp_->h_row.data(), nele_hess, iRow);
      std::copy_n(qp_->h_col.data(), nele_hess, jCol);
    } else {
      for (Index e = 0; e < nele_hess; ++e) values[e] = obj_factor * qp_->h_val[e];
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    qp_->v.assign(x, x + n);
    qp_->z_l.assign(z_L, z_L + n);
    qp_->z_u.assign(z_U, z_U + n);
    qp_->lambda.assign(lambda, lambda + m);
    qp_->finalized = true;
  }

 private:
  SparseQp* qp_;
};

// Owns the Ipopt applications and the TNLP; decides between a fresh optimisation and a
// re-optimisation of an unchanged structure.
class IpoptQpEngine {
 public:
  IpoptQpEngine() : tnlp_(new QpTnlp(&qp_)) {}

  SparseQp& qp() { return qp_; }

  // Creates the main application from the settings; returns an empty string or what failed.
  std::string Configure(const IpoptQpSettings& s) {
    settings_ = s;
    known_structure_ = false;
    fallback_ = nullptr;
    return MakeApplication(s.mehrotra, &main_);
  }

  // Runs Ipopt from qp_.v0 (and the multipliers when warm). Mehrotra's algorithm takes every
  // step without a line search and so has no restoration phase and no infeasibility detection:
  // when it ends without a verdict, standard Ipopt (filter line search) solves once more, cold.
  Ipopt::ApplicationReturnStatus Optimize(bool warm, int* iterations) {
    Ipopt::SmartPtr<Ipopt::OptionsList> o = main_->Options();
    o->SetStringValue("warm_start_init_point", warm ? "yes" : "no");
    o->SetNumericValue("mu_init", warm ? settings_.warm_start_mu_init : 0.1);
    qp_.finalized = false;
    BuildSignature();
    Ipopt::ApplicationReturnStatus status;
    if (known_structure_ && signature_ == last_signature_) {
      o->SetStringValue("warm_start_same_structure", "yes");
      status = main_->ReOptimizeTNLP(tnlp_);
    } else {
      o->SetStringValue("warm_start_same_structure", "no");
      status = main_->OptimizeTNLP(tnlp_);
      last_signature_ = signature_;
    }
    // A run that failed before building the algorithm cannot be re-optimised.
    known_structure_ = status > Ipopt::Not_Enough_Degrees_Of_Freedom &&
                       status != Ipopt::Invalid_Number_Detected;
    *iterations = IterationCount(main_);

    const bool no_verdict = status == Ipopt::Maximum_Iterations_Exceeded ||
                            status == Ipopt::Search_Direction_Becomes_Too_Small ||
                            status == Ipopt::Error_In_Step_Computation ||
                            status == Ipopt::Diverging_Iterates ||
                            status == Ipopt::Solved_To_Acceptable_Level;
    const int remaining = settings_.max_iterations - *iterations;
    if (!settings_.mehrotra || !no_verdict || remaining <= 0 || !qp_.finalized) return status;
    if (Ipopt::IsNull(fallback_) && !MakeApplication(false, &fallback_).empty()) {
      fallback_ = nullptr;
      return status;
    }
    fallback_->Options()->SetIntegerValue("max_iter", remaining);
    const SparseQp::Point main_point = qp_.Final();
    qp_.finalized = false;
    const Ipopt::ApplicationReturnStatus second = fallback_->OptimizeTNLP(tnlp_);
    *iterations += IterationCount(fallback_);
    // Keep an acceptable Mehrotra point unless standard Ipopt reached a verdict.
    const bool verdict = second == Ipopt::Solve_Succeeded ||
                         second == Ipopt::Infeasible_Problem_Detected ||
                         second == Ipopt::Diverging_Iterates;
    if (!qp_.finalized || (!verdict && status == Ipopt::Solved_To_Acceptable_Level)) {
      qp_.Restore(main_point);
      return status;
    }
    return second;
  }

 private:
  // What Ipopt fixes at its first optimisation: sizes, sparsity, finite and equal bounds.
  void BuildSignature() {
    signature_.clear();
    signature_.push_back(qp_.n);
    signature_.push_back(qp_.m);
    auto code = [](double lo, double up) {
      return (lo > -kIpoptInfinity ? 1 : 0) | (up < kIpoptInfinity ? 2 : 0) | (lo == up ? 4 : 0);
    };
    for (int i = 0; i < qp_.n; ++i) signature_.push_back(code(qp_.v_l[i], qp_.v_u[i]));
    for (int i = 0; i < qp_.m; ++i) signature_.push_back(code(qp_.g_l[i], qp_.g_u[i]));
    for (const auto* a : {&qp_.h_row, &qp_.h_col, &qp_.j_row, &qp_.j_col}) {
      signature_.push_back(static_cast<int>(a->size()));
      signature_.insert(signature_.end(), a->begin(), a->end());
    }
  }

  // A silent application with the options of the settings (Mehrotra on or off).
  std::string MakeApplication(bool mehrotra, Ipopt::SmartPtr<Ipopt::IpoptApplication>* app) {
    *app = new Ipopt::IpoptApplication();
    Ipopt::SmartPtr<Ipopt::OptionsList> o = (*app)->Options();
    const IpoptQpSettings& s = settings_;
    std::string refused;
    auto check = [&](bool ok, const char* name) {
      if (!ok && refused.empty()) refused = std::string("Ipopt refused option '") + name + "'";
    };
    check(o->SetIntegerValue("print_level", s.print_level), "print_level");
    check(o->SetStringValue("sb", "yes"), "sb");
    check(o->SetNumericValue("tol", s.tolerance), "tol");
    check(o->SetIntegerValue("max_iter", MainIterationLimit()), "max_iter");
    check(o->SetStringValue("hessian_approximation", "exact"), "hessian_approximation");
    check(o->SetStringValue("hessian_constant", "yes"), "hessian_constant");
    check(o->SetStringValue("jac_c_constant", "yes"), "jac_c_constant");
    check(o->SetStringValue("jac_d_constant", "yes"), "jac_d_constant");
    check(o->SetStringValue("linear_solver", "mumps"), "linear_solver");
    check(o->SetStringValue("mehrotra_algorithm", mehrotra ? "yes" : "no"), "mehrotra_algorithm");
    check(o->SetIntegerValue("min_refinement_steps", 0), "min_refinement_steps");
    check(o->SetNumericValue("bound_relax_factor", s.bound_relax_factor), "bound_relax_factor");
    for (const char* name : {"warm_start_bound_push", "warm_start_bound_frac",
                             "warm_start_slack_bound_push", "warm_start_slack_bound_frac",
                             "warm_start_mult_bound_push"}) {
      check(o->SetNumericValue(name, s.warm_start_push), name);
    }
    if (!refused.empty()) return refused;
    // Initialise from an empty stream: no ipopt.opt from the working directory is read.
    std::istringstream no_options_file;
    if ((*app)->Initialize(no_options_file) != Ipopt::Solve_Succeeded) {
      return "Ipopt initialisation failed";
    }
    return "";
  }

  int MainIterationLimit() const {
    return settings_.mehrotra ? std::min(settings_.max_iterations, settings_.mehrotra_max_iterations)
                              : settings_.max_iterations;
  }

  static int IterationCount(const Ipopt::SmartPtr<Ipopt::IpoptApplication>& app) {
    Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
    return Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  }

  SparseQp qp_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> main_, fallback_;
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp_;
  IpoptQpSettings settings_;
  std::vector<int> signature_, last_signature_;
  bool known_structure_ = false;
};

namespace {

// Ipopt's return status as a QpStatus, with a message for everything but success.
QpStatus MapStatus(Ipopt::ApplicationReturnStatus status, std::string* message) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return QpStatus::kSolved;
    case Ipopt::Solved_To_Acceptable_Level:
      *message = "Ipopt: solved to acceptable level only";
      return QpStatus::kInaccurate;
    case Ipopt::Infeasible_Problem_Detected:
      *message = "Ipopt: infeasible problem detected";
      return QpStatus::kPrimalInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
      *message = "Ipopt: maximum number of iterations exceeded";
      return QpStatus::kMaxIterations;
    case Ipopt::Diverging_Iterates:
      *message = "Ipopt: diverging iterates (unbounded problem)";
      return QpStatus::kDualInfeasible;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      *message = "Ipopt: not enough degrees of freedom (more equality constraints than variables)";
      return QpStatus::kInvalidInput;
    case Ipopt::Invalid_Problem_Definition:
      *message = "Ipopt: invalid problem definition";
      return QpStatus::kInvalidInput;
    case Ipopt::Invalid_Option:
      *message = "Ipopt: invalid option";
      return QpStatus::kInvalidInput;
    case Ipopt::Invalid_Number_Detected:
      *message = "Ipopt: invalid number (NaN or inf) detected";
      return QpStatus::kInvalidInput;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      *message = "Ipopt: search direction becomes too small";
      return QpStatus::kInaccurate;
    case Ipopt::Restoration_Failed:
      *message = "Ipopt: restoration phase failed";
      return QpStatus::kInaccurate;
    case Ipopt::Error_In_Step_Computation:
      *message = "Ipopt: error in step computation";
      return QpStatus::kInaccurate;
    default:
      *message = "Ipopt: return status " + std::to_string(static_cast<int>(status));
      return QpStatus::kInaccurate;
  }
}

std::string ValidateSettings(const IpoptQpSettings& s) {
  auto bad = [](const char* field, double value, const char* range) {
    return std::string("IpoptQpSettings.") + field + " = " + FormatNumber(value) +
           " is out of range: " + range;
  };
  if (!(s.tolerance > 0.0) || !std::isfinite(s.tolerance)) return bad("tolerance", s.tolerance, "> 0");
  if (s.max_iterations < 0) return bad("max_iterations", s.max_iterations, ">= 0");
  if (s.mehrotra_max_iterations < 1) {
    return bad("mehrotra_max_iterations", s.mehrotra_max_iterations, ">= 1");
  }
  if (s.print_level < 0 || s.print_level > 12) return bad("print_level", s.print_level, "0..12");
  if (!(s.bound_relax_factor >= 0.0) || !std::isfinite(s.bound_relax_factor)) {
    return bad("bound_relax_factor", s.bound_relax_factor, ">= 0");
  }
  if (!(s.warm_start_push > 0.0) || !(s.warm_start_push < 0.5)) {
    return bad("warm_start_push", s.warm_start_push, "(0, 0.5)");
  }
  if (!(s.warm_start_mu_init > 0.0) || !std::isfinite(s.warm_start_mu_init)) {
    return bad("warm_start_mu_init", s.warm_start_mu_init, "> 0");
  }
  return "";
}

// Relative tolerance on a hard row that no decision variable can change.
constexpr double kConstantRowTolerance = 1e-9;

}  // namespace
}  // namespace internal

template <int NX, int NU>
IpoptOcpQpSolver<NX, NU>::IpoptOcpQpSolver() = default;
template <int NX, int NU>
IpoptOcpQpSolver<NX, NU>::~IpoptOcpQpSolver() = default;
template <int NX, int NU>
IpoptOcpQpSolver<NX, NU>::IpoptOcpQpSolver(IpoptOcpQpSolver&&) noexcept = default;
template <int NX, int NU>
IpoptOcpQpSolver<NX, NU>& IpoptOcpQpSolver<NX, NU>::operator=(IpoptOcpQpSolver&&) noexcept =
    default;

template <int NX, int NU>
QpResult IpoptOcpQpSolver<NX, NU>::Setup(const OcpQp<NX, NU>& problem,
                                         const IpoptQpSettings& settings) {
  QpResult result;
  is_setup_ = false;
  sized_ = false;
  have_solution_ = false;
  guess_pending_ = false;
  result.message = internal::ValidateSettings(settings);
  if (!result.message.empty()) return result;
  settings_ = settings;

  // Fresh Ipopt application and NLP for the new sizes.
  engine_ = std::make_unique<internal::IpoptQpEngine>();
  result.message = engine_->Configure(settings_);
  if (!result.message.empty()) {
    engine_.reset();
    return result;
  }
  is_setup_ = true;

  // The sizes of this problem are the structure every UpdateProblem() must keep.
  setup_rows_.assign(std::max(problem.horizon + 1, 0), 0);
  for (int k = 0; k <= problem.horizon && k < static_cast<int>(problem.C.size()); ++k) {
    setup_rows_[k] = static_cast<int>(problem.C[k].rows());
  }
  UpdateProblem(problem);
  if (!invalid_.empty()) {
    result.message = invalid_;
    return result;
  }
  result.status = QpStatus::kSolved;
  return result;
}

template <int NX, int NU>
std::string IpoptOcpQpSolver<NX, NU>::CheckSizes() const {
  if (problem_.horizon + 1 != static_cast<int>(setup_rows_.size())) {
    return "horizon " + std::to_string(problem_.horizon) + " differs from the horizon " +
           std::to_string(static_cast<int>(setup_rows_.size()) - 1) + " of Setup()";
  }
  for (int k = 0; k <= problem_.horizon; ++k) {
    if (problem_.C[k].rows() != setup_rows_[k]) {
      return "stage " + std::to_string(k) + " has " + std::to_string(problem_.C[k].rows()) +
             " rows but " + std::to_string(setup_rows_[k]) + " at Setup()";
    }
  }
  return "";
}

template <int NX, int NU>
void IpoptOcpQpSolver<NX, NU>::UpdateProblem(const OcpQp<NX, NU>& problem) {
  SLOSHDOCK_ASSERT(is_setup_, "IpoptOcpQpSolver::UpdateProblem before a successful Setup");
  problem_ = problem;
  invalid_ = ValidateOcpQp(problem_);
  if (invalid_.empty()) invalid_ = CheckSizes();
  if (!invalid_.empty()) return;
  if (!sized_) {
    solution_.Resize(problem_);
    guess_.Resize(problem_);
    sized_ = true;
  }
  BuildNlp();
}

template <int NX, int NU>
void IpoptOcpQpSolver<NX, NU>::WarmStart(const OcpQpSolution<NX, NU>& guess) {
  SLOSHDOCK_ASSERT(is_setup_, "IpoptOcpQpSolver::WarmStart before a successful Setup");
  const int N = problem_.horizon;
  bool sizes_ok = static_cast<int>(guess.x.size()) == N + 1 &&
                  static_cast<int>(guess.u.size()) == N && static_cast<int>(guess.pi.size()) == N &&
                  static_cast<int>(guess.lam_u_lower.size()) == N &&
                  static_cast<int>(guess.lam_u_upper.size()) == N &&
                  static_cast<int>(guess.lam_lower.size()) == N + 1 &&
                  static_cast<int>(guess.lam_upper.size()) == N + 1 &&
                  static_cast<int>(guess.slack_lower.size()) == N + 1 &&
                  static_cast<int>(guess.slack_upper.size()) == N + 1;
  for (int k = 0; sizes_ok && k <= N; ++k) {
    const Eigen::Index m = problem_.C[k].rows();
    sizes_ok = guess.lam_lower[k].size() == m && guess.lam_upper[k].size() == m &&
               guess.slack_lower[k].size() == m && guess.slack_upper[k].size() == m;
  }
  SLOSHDOCK_ASSERT(sizes_ok, "IpoptOcpQpSolver::WarmStart: guess sizes differ from the problem");
  guess_ = guess;
  guess_pending_ = true;
}

template <int NX, int NU>
void IpoptOcpQpSolver<NX, NU>::BuildNlp() {
  const OcpQp<NX, NU>& p = problem_;
  const int N = p.horizon;
  internal::SparseQp& qp = engine_->qp();
  qp.Clear();

  // Classify every general row and number the slack variables after u_0, x_1, ..., x_N.
  int n = N * (NX + NU);
  rows_.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    const Eigen::Index m = p.C[k].rows();
    rows_[k].assign(m, RowMap());
    for (Eigen::Index i = 0; i < m; ++i) {
      RowMap& row = rows_[k][i];
      const bool lower_finite = std::isfinite(p.lower[k](i));
      const bool upper_finite = std::isfinite(p.upper[k](i));
      const bool depends = (k >= 1 && (p.C[k].row(i).array() != 0.0).any()) ||
                           (k < N && (p.D[k].row(i).array() != 0.0).any());
      const bool soft = p.soft_l1[k](i) > 0.0 || p.soft_l2[k](i) > 0.0;
      if (!lower_finite && !upper_finite) {
        row.kind = RowKind::kFree;
      } else if (!depends) {
        row.kind = RowKind::kConstant;
      } else if (soft) {
        row.kind = RowKind::kSoft;
        if (lower_finite) row.slack_lower = n++;
        if (upper_finite) row.slack_upper = n++;
      } else {
        row.kind = RowKind::kHard;
      }
    }
  }
  qp.n = n;

  // Variable bounds and linear cost: inputs boxed, states free, slacks >= 0.
  qp.v_l.assign(n, -internal::kIpoptInfinity);
  qp.v_u.assign(n, internal::kIpoptInfinity);
  qp.c.assign(n, 0.0);
  for (int k = 0; k < N; ++k) {
    typename OcpQp<NX, NU>::VecU r = p.r[k];
    if (k == 0) r += p.S[0] * p.x0;
    for (int j = 0; j < NU; ++j) {
      qp.v_l[InputIndex(k) + j] = internal::ToIpoptBound(p.u_lower[k](j));
      qp.v_u[InputIndex(k) + j] = internal::ToIpoptBound(p.u_upper[k](j));
      qp.c[InputIndex(k) + j] = r(j);
    }
  }
  for (int k = 1; k <= N; ++k) {
    for (int j = 0; j < NX; ++j) qp.c[StateIndex(k) + j] = p.q[k](j);
  }
  for (int k = 0; k <= N; ++k) {
    for (std::size_t i = 0; i < rows_[k].size(); ++i) {
      for (int s : {rows_[k][i].slack_lower, rows_[k][i].slack_upper}) {
        if (s < 0) continue;
        qp.v_l[s] = 0.0;
        qp.c[s] = p.soft_l1[k](i);
      }
    }
  }

  // Hessian, lower triangle: R_k and Q_k blocks, S_k below the diagonal (u_k comes after x_k),
  // soft_l2 on the slacks.
  auto hess = [&qp](int r, int c, double value) {
    qp.h_row.push_back(r);
    qp.h_col.push_back(c);
    qp.h_val.push_back(value);
  };
  for (int k = 0; k <= N; ++k) {
    if (k >= 1) {
      for (int i = 0; i < NX; ++i) {
        for (int j = 0; j <= i; ++j) hess(StateIndex(k) + i, StateIndex(k) + j, p.Q[k](i, j));
      }
    }
    if (k < N) {
      for (int i = 0; i < NU; ++i) {
        if (k >= 1) {
          for (int j = 0; j < NX; ++j) hess(InputIndex(k) + i, StateIndex(k) + j, p.S[k](i, j));
        }
        for (int j = 0; j <= i; ++j) hess(InputIndex(k) + i, InputIndex(k) + j, p.R[k](i, j));
      }
    }
    for (std::size_t i = 0; i < rows_[k].size(); ++i) {
      for (int s : {rows_[k][i].slack_lower, rows_[k][i].slack_upper}) {
        if (s >= 0) hess(s, s, p.soft_l2[k](i));
      }
    }
  }

  // Constraints: dynamics equalities first, then the general rows stage by stage.
  int con = 0;
  auto jac = [&qp, &con](int c, double value) {
    qp.j_row.push_back(con);
    qp.j_col.push_back(c);
    qp.j_val.push_back(value);
  };
  auto bounds = [&qp](double lo, double up) {
    qp.g_l.push_back(internal::ToIpoptBound(lo));
    qp.g_u.push_back(internal::ToIpoptBound(up));
  };
  for (int k = 0; k < N; ++k) {
    typename OcpQp<NX, NU>::VecX rhs = -p.b[k];
    if (k == 0) rhs -= p.A[0] * p.x0;
    for (int i = 0; i < NX; ++i, ++con) {
      if (k >= 1) {
        for (int j = 0; j < NX; ++j) jac(StateIndex(k) + j, p.A[k](i, j));
      }
      for (int j = 0; j < NU; ++j) jac(InputIndex(k) + j, p.B[k](i, j));
      jac(StateIndex(k + 1) + i, -1.0);
      bounds(rhs(i), rhs(i));
    }
  }
  for (int k = 0; k <= N; ++k) {
    for (std::size_t i = 0; i < rows_[k].size(); ++i) {
      RowMap& row = rows_[k][i];
      if (row.kind != RowKind::kHard && row.kind != RowKind::kSoft) continue;
      // Stage 0 moves the fixed C_0 x0 into the bounds.
      const double offset = k == 0 ? p.C[0].row(i).dot(p.x0) : 0.0;
      auto entries = [&](int slack, double sign) {
        if (k >= 1) {
          for (int j = 0; j < NX; ++j) jac(StateIndex(k) + j, p.C[k](i, j));
        }
        if (k < N) {
          for (int j = 0; j < NU; ++j) jac(InputIndex(k) + j, p.D[k](i, j));
        }
        if (slack >= 0) jac(slack, sign);
      };
      if (row.kind == RowKind::kHard) {
        entries(-1, 0.0);
        bounds(p.lower[k](i) - offset, p.upper[k](i) - offset);
        row.con_lower = row.con_upper = con++;
        continue;
      }
      if (row.slack_lower >= 0) {
        entries(row.slack_lower, 1.0);
        bounds(p.lower[k](i) - offset, kInfinity);
        row.con_lower = con++;
      }
      if (row.slack_upper >= 0) {
        entries(row.slack_upper, -1.0);
        bounds(-kInfinity, p.upper[k](i) - offset);
        row.con_upper = con++;
      }
    }
  }
  qp.m = con;
}

template <int NX, int NU>
void IpoptOcpQpSolver<NX, NU>::FillStartingPoint(const OcpQpSolution<NX, NU>& start, bool warm) {
  const OcpQp<NX, NU>& p = problem_;
  const int N = p.horizon;
  internal::SparseQp& qp = engine_->qp();
  qp.v0.assign(qp.n, 0.0);
  qp.z_l0.assign(qp.n, 0.0);
  qp.z_u0.assign(qp.n, 0.0);
  qp.lambda0.assign(qp.m, 0.0);
  if (!warm) return;

  // Primal point and the multipliers of the input box and the dynamics.
  for (int k = 0; k < N; ++k) {
    for (int j = 0; j < NU; ++j) {
      qp.v0[InputIndex(k) + j] = start.u[k](j);
      qp.z_l0[InputIndex(k) + j] = start.lam_u_lower[k](j);
      qp.z_u0[InputIndex(k) + j] = start.lam_u_upper[k](j);
    }
    for (int j = 0; j < NX; ++j) {
      qp.v0[StateIndex(k + 1) + j] = start.x[k + 1](j);
      qp.lambda0[k * NX + j] = start.pi[k](j);
    }
  }
  // Rows: lambda = lam_upper - lam_lower; a slack's bound multiplier follows from its
  // stationarity soft_l1 + soft_l2 s - lam - z = 0.
  for (int k = 0; k <= N; ++k) {
    for (std::size_t i = 0; i < rows_[k].size(); ++i) {
      const RowMap& row = rows_[k][i];
      const double lam_lo = start.lam_lower[k](i), lam_up = start.lam_upper[k](i);
      if (row.kind == RowKind::kHard) {
        qp.lambda0[row.con_lower] = lam_up - lam_lo;
      } else if (row.kind == RowKind::kSoft) {
        const double l1 = p.soft_l1[k](i), l2 = p.soft_l2[k](i);
        if (row.slack_lower >= 0) {
          const double s = std::max(start.slack_lower[k](i), 0.0);
          qp.v0[row.slack_lower] = s;
          qp.z_l0[row.slack_lower] = std::max(l1 + l2 * s - lam_lo, 0.0);
          qp.lambda0[row.con_lower] = -lam_lo;
        }
        if (row.slack_upper >= 0) {
          const double s = std::max(start.slack_upper[k](i), 0.0);
          qp.v0[row.slack_upper] = s;
          qp.z_l0[row.slack_upper] = std::max(l1 + l2 * s - lam_up, 0.0);
          qp.lambda0[row.con_upper] = lam_up;
        }
      }
    }
  }
}

template <int NX, int NU>
void IpoptOcpQpSolver<NX, NU>::ExtractSolution() {
  const OcpQp<NX, NU>& p = problem_;
  const int N = p.horizon;
  const internal::SparseQp& qp = engine_->qp();
  OcpQpSolution<NX, NU>& s = solution_;

  // Trajectory, dynamics multipliers and input-box multipliers.
  s.x[0] = p.x0;
  for (int k = 0; k < N; ++k) {
    for (int j = 0; j < NU; ++j) {
      s.u[k](j) = qp.v[InputIndex(k) + j];
      s.lam_u_lower[k](j) = std::max(qp.z_l[InputIndex(k) + j], 0.0);
      s.lam_u_upper[k](j) = std::max(qp.z_u[InputIndex(k) + j], 0.0);
    }
    for (int j = 0; j < NX; ++j) {
      s.x[k + 1](j) = qp.v[StateIndex(k + 1) + j];
      s.pi[k](j) = qp.lambda[k * NX + j];
    }
  }

  // Row multipliers and slacks; constant rows in closed form.
  for (int k = 0; k <= N; ++k) {
    s.lam_lower[k].setZero();
    s.lam_upper[k].setZero();
    s.slack_lower[k].setZero();
    s.slack_upper[k].setZero();
    for (std::size_t i = 0; i < rows_[k].size(); ++i) {
      const RowMap& row = rows_[k][i];
      if (row.kind == RowKind::kHard) {
        const double lambda = qp.lambda[row.con_lower];
        s.lam_upper[k](i) = std::max(lambda, 0.0);
        s.lam_lower[k](i) = std::max(-lambda, 0.0);
      } else if (row.kind == RowKind::kSoft) {
        if (row.slack_lower >= 0) {
          s.slack_lower[k](i) = std::max(qp.v[row.slack_lower], 0.0);
          s.lam_lower[k](i) = std::max(-qp.lambda[row.con_lower], 0.0);
        }
        if (row.slack_upper >= 0) {
          s.slack_upper[k](i) = std::max(qp.v[row.slack_upper], 0.0);
          s.lam_upper[k](i) = std::max(qp.lambda[row.con_upper], 0.0);
        }
      } else if (row.kind == RowKind::kConstant &&
                 (p.soft_l1[k](i) > 0.0 || p.soft_l2[k](i) > 0.0)) {
        const double value = k == 0 ? p.C[0].row(i).dot(p.x0) : 0.0;
        const double l1 = p.soft_l1[k](i), l2 = p.soft_l2[k](i);
        const double below = std::max(p.lower[k](i) - value, 0.0);
        const double above = std::max(value - p.upper[k](i), 0.0);
        s.slack_lower[k](i) = below;
        s.slack_upper[k](i) = above;
        s.lam_lower[k](i) = below > 0.0 ? l1 + l2 * below : 0.0;
        s.lam_upper[k](i) = above > 0.0 ? l1 + l2 * above : 0.0;
      }
    }
  }

  // Fixed inputs (u_lower == u_upper) are parameters inside Ipopt, which then reports no bound
  // multiplier: recover it from stationarity in u.
  for (int k = 0; k < N; ++k) {
    if (!(p.u_lower[k].array() == p.u_upper[k].array()).any()) continue;
    typename OcpQp<NX, NU>::VecU g = p.R[k] * s.u[k] + p.S[k] * s.x[k] + p.r[k] +
                                     p.B[k].transpose() * s.pi[k];
    if (p.D[k].rows() > 0) g += p.D[k].transpose() * (s.lam_upper[k] - s.lam_lower[k]);
    for (int j = 0; j < NU; ++j) {
      if (p.u_lower[k](j) != p.u_upper[k](j)) continue;
      s.lam_u_upper[k](j) = std::max(-g(j), 0.0);
      s.lam_u_lower[k](j) = std::max(g(j), 0.0);
    }
  }
}

template <int NX, int NU>
void IpoptOcpQpSolver<NX, NU>::FillResiduals(QpResult* result) const {
  const OcpQp<NX, NU>& p = problem_;
  const OcpQpSolution<NX, NU>& s = solution_;
  const int N = p.horizon;

  // Primal: hard constraints, soft rows net of their slacks, slack signs.
  double hard = 0.0, soft_without_slack = 0.0;
  OcpQpViolation(p, s, &hard, &soft_without_slack);
  double primal = hard, max_slack = 0.0;
  for (int k = 0; k <= N; ++k) {
    Eigen::VectorXd row = p.C[k] * s.x[k];
    if (k < N) row += p.D[k] * s.u[k];
    for (Eigen::Index i = 0; i < row.size(); ++i) {
      if (!(p.soft_l1[k](i) > 0.0 || p.soft_l2[k](i) > 0.0)) continue;
      const double lo = s.slack_lower[k](i), up = s.slack_upper[k](i);
      primal = std::max({primal, p.lower[k](i) - lo - row(i), row(i) - p.upper[k](i) - up, -lo, -up});
      max_slack = std::max({max_slack, lo, up});
    }
  }

  // Dual: gradient of the Lagrangian in u_k, x_k and the implied slack bound multipliers.
  double dual = 0.0;
  for (int k = 0; k <= N; ++k) {
    const Eigen::VectorXd lam = s.lam_upper[k] - s.lam_lower[k];
    if (k < N) {
      typename OcpQp<NX, NU>::VecU gu = p.R[k] * s.u[k] + p.S[k] * s.x[k] + p.r[k] +
                                        p.B[k].transpose() * s.pi[k] + s.lam_u_upper[k] -
                                        s.lam_u_lower[k];
      if (lam.size() > 0) gu += p.D[k].transpose() * lam;
      dual = std::max(dual, gu.template lpNorm<Eigen::Infinity>());
    }
    if (k >= 1) {
      typename OcpQp<NX, NU>::VecX gx = p.Q[k] * s.x[k] + p.q[k] - s.pi[k - 1];
      if (k < N) gx += p.S[k].transpose() * s.u[k] + p.A[k].transpose() * s.pi[k];
      if (lam.size() > 0) gx += p.C[k].transpose() * lam;
      dual = std::max(dual, gx.template lpNorm<Eigen::Infinity>());
    }
    for (Eigen::Index i = 0; i < lam.size(); ++i) {
      const double l1 = p.soft_l1[k](i), l2 = p.soft_l2[k](i);
      if (!(l1 > 0.0 || l2 > 0.0)) continue;
      dual = std::max(dual, s.lam_lower[k](i) - l1 - l2 * s.slack_lower[k](i));
      dual = std::max(dual, s.lam_upper[k](i) - l1 - l2 * s.slack_upper[k](i));
    }
  }
  result->primal_residual = primal;
  result->dual_residual = dual;
  result->max_slack = max_slack;
  result->objective = OcpQpObjective(p, s);
}

template <int NX, int NU>
QpResult IpoptOcpQpSolver<NX, NU>::Solve() {
  const auto start_time = std::chrono::steady_clock::now();
  QpResult result;
  auto finish = [&]() {
    guess_pending_ = false;
    result.solve_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    return result;
  };
  if (!is_setup_ || !invalid_.empty()) {
    result.status = QpStatus::kInvalidInput;
    result.message = is_setup_ ? invalid_ : "Solve() without a successful Setup()";
    return finish();
  }

  // A hard row that no decision variable changes either holds or makes the problem infeasible.
  for (int k = 0; k <= problem_.horizon; ++k) {
    for (std::size_t i = 0; i < rows_[k].size(); ++i) {
      if (rows_[k][i].kind != RowKind::kConstant || problem_.soft_l1[k](i) > 0.0 ||
          problem_.soft_l2[k](i) > 0.0) {
        continue;
      }
      const double value = k == 0 ? problem_.C[0].row(i).dot(problem_.x0) : 0.0;
      const double lo = problem_.lower[k](i), up = problem_.upper[k](i);
      const double tol_lo = internal::kConstantRowTolerance * (1.0 + std::abs(lo));
      const double tol_up = internal::kConstantRowTolerance * (1.0 + std::abs(up));
      if (value < lo - tol_lo || value > up + tol_up) {
        result.status = QpStatus::kPrimalInfeasible;
        result.message = "stage " + std::to_string(k) + " row " + std::to_string(i) +
                         " is hard, depends on no decision variable and is violated: value " +
                         FormatNumber(value) + " outside [" + FormatNumber(lo) + ", " +
                         FormatNumber(up) + "]";
        return finish();
      }
    }
  }

  // Starting point: a pending guess, else the previous solution when warm starting, else cold.
  const bool warm = guess_pending_ || (settings_.warm_start && have_solution_);
  FillStartingPoint(guess_pending_ ? guess_ : solution_, warm);

  const Ipopt::ApplicationReturnStatus status = engine_->Optimize(warm, &result.iterations);
  result.status = internal::MapStatus(status, &result.message);
  if (engine_->qp().finalized) {
    ExtractSolution();
    have_solution_ = result.status == QpStatus::kSolved || result.status == QpStatus::kInaccurate;
    FillResiduals(&result);
  }
  return finish();
}

// The sizes of ocp_qp.cc.
template class IpoptOcpQpSolver<6, 3>;
template class IpoptOcpQpSolver<12, 6>;
template class IpoptOcpQpSolver<2, 1>;

}  // namespace sloshdock::mpc
