#include "calibrate/surrogate.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "core/error.hpp"

namespace rocklab::calibrate {

namespace {

// (basis . c - y) / sigma, linear in the coefficients c.
class PointResidual final : public ceres::CostFunction {
 public:
  PointResidual(std::vector<double> basis, double y, double sigma)
      : basis_(std::move(basis)), y_(y), sigma_(sigma) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(basis_.size()));
  }
  bool Evaluate(double const* const* c, double* residual, double** jacobian) const override {
    double v = 0;
    for (std::size_t k = 0; k < basis_.size(); ++k) v += basis_[k] * c[0][k];
    residual[0] = (v - y_) / sigma_;
    if (jacobian != nullptr && jacobian[0] != nullptr) {
      for (std::size_t k = 0; k < basis_.size(); ++k) jacobian[0][k] = basis_[k] / sigma_;
    }
    return true;
  }

 private:
  std::vector<double> basis_;
  double y_, sigma_;
};

// lambda c_k for the curvature terms (k >= 1 + n): a weak pull to zero where the data are few.
class Ridge final : public ceres::CostFunction {
 public:
  Ridge(int terms, int first, double lambda) : terms_(terms), first_(first), lambda_(lambda) {
    set_num_residuals(terms - first);
    mutable_parameter_block_sizes()->push_back(terms);
  }
  bool Evaluate(double const* const* c, double* residual, double** jacobian) const override {
    for (int k = first_; k < terms_; ++k) residual[k - first_] = lambda_ * c[0][k];
    if (jacobian != nullptr && jacobian[0] != nullptr) {
      std::fill(jacobian[0], jacobian[0] + (terms_ - first_) * terms_, 0.0);
      for (int k = first_; k < terms_; ++k) jacobian[0][(k - first_) * terms_ + k] = lambda_;
    }
    return true;
  }

 private:
  int terms_, first_;
  double lambda_;
};

}  // namespace

std::vector<double> Quadratic::Basis(const std::vector<double>& x) const {
  std::vector<double> b;
  b.reserve(c_.size());
  b.push_back(1.0);
  for (int i = 0; i < n_; ++i) b.push_back(x[static_cast<std::size_t>(i)]);
  for (int i = 0; i < n_; ++i)
    b.push_back(x[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)]);
  if (cross_) {
    for (int i = 0; i < n_; ++i) {
      for (int j = i + 1; j < n_; ++j)
        b.push_back(x[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(j)]);
    }
  }
  return b;
}

double Quadratic::Value(const std::vector<double>& x) const {
  const std::vector<double> b = Basis(x);
  double v = 0;
  for (std::size_t k = 0; k < b.size(); ++k) v += b[k] * c_[k];
  return v;
}

std::vector<double> Quadratic::Gradient(const std::vector<double>& x) const {
  const auto n = static_cast<std::size_t>(n_);
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i) g[i] = c_[1 + i] + 2 * c_[1 + n + i] * x[i];
  if (cross_) {
    std::size_t k = 1 + 2 * n;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j, ++k) {
        g[i] += c_[k] * x[j];
        g[j] += c_[k] * x[i];
      }
    }
  }
  return g;
}

std::vector<std::vector<double>> Quadratic::Hessian() const {
  const auto n = static_cast<std::size_t>(n_);
  std::vector<std::vector<double>> h(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) h[i][i] = 2 * c_[1 + n + i];
  if (cross_) {
    std::size_t k = 1 + 2 * n;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j, ++k) h[i][j] = h[j][i] = c_[k];
    }
  }
  return h;
}

Quadratic FitQuadratic(const std::vector<std::vector<double>>& x, const std::vector<double>& y,
                       const std::vector<double>& sigma) {
  ROCKLAB_CHECK(!x.empty() && x.size() == y.size() && y.size() == sigma.size(),
                "a fit needs points, values and weights");
  const int n = static_cast<int>(x[0].size());
  const int points = static_cast<int>(x.size());
  const bool cross = points >= Quadratic::Terms(n, true);
  Quadratic q(n, cross);
  std::vector<double>& c = q.coefficients();
  double mean = 0;
  for (const double v : y) mean += v;
  c[0] = mean / points;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (int k = 0; k < points; ++k) {
    problem.AddResidualBlock(
        new PointResidual(q.Basis(x[static_cast<std::size_t>(k)]), y[static_cast<std::size_t>(k)],
                          sigma[static_cast<std::size_t>(k)]),
        nullptr, c.data());
  }
  const int terms = Quadratic::Terms(n, cross);
  if (points < terms) {
    // The ridge's scale: the data's spread in units of their weights.
    double spread = 0;
    for (int k = 0; k < points; ++k)
      spread = std::max(spread, std::abs(y[static_cast<std::size_t>(k)] - c[0]) /
                                    sigma[static_cast<std::size_t>(k)]);
    problem.AddResidualBlock(
        new Ridge(terms, 1 + n,
                  1e-3 / std::max(spread, 1e-12) * std::sqrt(static_cast<double>(points))),
        nullptr, c.data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  options.max_num_iterations = 10;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  ROCKLAB_CHECK(summary.IsSolutionUsable(),
                "the response surface fit failed: " + summary.BriefReport());
  return q;
}

double Surrogate::Objective(const std::vector<Target>& t, const std::vector<double>& x) const {
  double j = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double r = (targets[k].Value(x) - t[k].value) / t[k].uncertainty;
    j += t[k].weight * r * r;
  }
  return j;
}

Surrogate FitSurrogate(const std::vector<Evaluation>& evaluations,
                       const std::vector<Target>& targets, int realisations) {
  std::vector<std::vector<double>> x;
  std::vector<const Evaluation*> ok;
  for (const Evaluation& e : evaluations) {
    if (e.ok) {
      x.push_back(e.unit);
      ok.push_back(&e);
    }
  }
  ROCKLAB_CHECK(ok.size() >= 2, "a response surface needs two successful evaluations");
  Surrogate s;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    std::vector<double> y, sigma;
    for (const Evaluation* e : ok) {
      y.push_back(e->mean[t]);
      const double se = e->spread[t] / std::sqrt(static_cast<double>(realisations));
      sigma.push_back(std::max(std::isfinite(se) ? se : 0.0, 0.01 * targets[t].uncertainty));
    }
    s.targets.push_back(FitQuadratic(x, y, sigma));
  }
  return s;
}

std::vector<Evaluation> Nearest(const std::vector<Evaluation>& evaluations,
                                const std::vector<double>& at, std::size_t count) {
  std::vector<Evaluation> near;
  for (const Evaluation& e : evaluations) {
    if (e.ok) near.push_back(e);
  }
  const auto d2 = [&at](const Evaluation& e) {
    double d = 0;
    for (std::size_t k = 0; k < at.size(); ++k) d += (e.unit[k] - at[k]) * (e.unit[k] - at[k]);
    return d;
  };
  std::stable_sort(near.begin(), near.end(),
                   [&d2](const Evaluation& a, const Evaluation& b) { return d2(a) < d2(b); });
  if (near.size() > count) near.resize(count);
  return near;
}

std::vector<double> MinimiseSurrogate(const Surrogate& s, const std::vector<Target>& targets,
                                      const std::vector<double>& start,
                                      const std::vector<double>& lo,
                                      const std::vector<double>& hi) {
  const unsigned n = static_cast<unsigned>(start.size());
  std::vector<double> centre(n);
  for (unsigned k = 0; k < n; ++k) centre[k] = 0.5 * (lo[k] + hi[k]);
  struct Context {
    const Surrogate* s;
    const std::vector<Target>* t;
  } context{&s, &targets};
  std::vector<double> best = start;
  double best_f = s.Objective(targets, start);
  for (const std::vector<double>& x0 : {start, centre}) {
    nlopt::opt opt(nlopt::LN_BOBYQA, n);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    std::vector<double> step(n);
    for (unsigned k = 0; k < n; ++k) step[k] = std::max(1e-6, 0.25 * (hi[k] - lo[k]));
    opt.set_initial_step(step);
    opt.set_xtol_abs(std::vector<double>(n, 1e-7));
    opt.set_maxeval(4000);
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
          const auto* c = static_cast<Context*>(data);
          return c->s->Objective(*c->t, x);
        },
        &context);
    std::vector<double> x = x0;
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::runtime_error&) {
      f = s.Objective(targets, x);
    }
    if (f < best_f) {
      best_f = f;
      best = x;
    }
  }
  return best;
}

Uncertainty UncertaintyAt(const Surrogate& s, const std::vector<Target>& targets,
                          const std::vector<Parameter>& parameters,
                          const std::vector<double>& best) {
  const auto n = static_cast<Eigen::Index>(best.size());
  // The Gauss-Newton Hessian of J_s (positive semi-definite): sum_t 2 w_t grad s_t grad s_t^T /
  // u_t^2.
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  std::vector<std::vector<double>> grads;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const std::vector<double> g = s.targets[t].Gradient(best);
    grads.push_back(g);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        h(i, j) += 2 * targets[t].weight * g[static_cast<std::size_t>(i)] *
                   g[static_cast<std::size_t>(j)] /
                   (targets[t].uncertainty * targets[t].uncertainty);
      }
    }
  }
  Uncertainty u;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  u.sd.assign(best.size(), nan);
  u.low.assign(best.size(), nan);
  u.high.assign(best.size(), nan);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(h);
  if (lu.isInvertible()) {
    const Eigen::MatrixXd cov = 2.0 * lu.inverse();
    for (Eigen::Index k = 0; k < n; ++k) {
      const Parameter& p = parameters[static_cast<std::size_t>(k)];
      const double value = p.FromUnit(best[static_cast<std::size_t>(k)]);
      if (!(cov(k, k) > 0)) continue;
      const double su = std::sqrt(cov(k, k));
      if (p.scaling == Scaling::kLog) {
        const double sl = su * std::log(p.max / p.min);
        u.sd[static_cast<std::size_t>(k)] = value * sl;
        u.low[static_cast<std::size_t>(k)] = value * std::exp(-1.96 * sl);
        u.high[static_cast<std::size_t>(k)] = value * std::exp(1.96 * sl);
      } else {
        const double sd = su * (p.max - p.min);
        u.sd[static_cast<std::size_t>(k)] = sd;
        u.low[static_cast<std::size_t>(k)] = value - 1.96 * sd;
        u.high[static_cast<std::size_t>(k)] = value + 1.96 * sd;
      }
    }
  }
  for (std::size_t t = 0; t < targets.size(); ++t) {
    std::vector<double> row;
    const double st = s.targets[t].Value(best);
    for (std::size_t k = 0; k < best.size(); ++k) {
      const Parameter& p = parameters[k];
      // d s / d u, and d u / d ln p = 1 / ln(max / min) (log) or d u / d p = 1 / (max - min).
      const double dsdu = grads[t][k];
      const double value = p.FromUnit(best[k]);
      const double dlnp = p.scaling == Scaling::kLog ? dsdu / std::log(p.max / p.min)
                                                     : dsdu / (p.max - p.min) * value;
      row.push_back(st != 0 ? dlnp / st : nan);
    }
    u.sensitivity.push_back(row);
  }
  return u;
}

}  // namespace rocklab::calibrate
