// The response surface of the staged search: a quadratic in the unit-cube coordinates per target,
//   s(x) = c0 + sum_i g_i x_i + sum_{i<=j} h_ij x_i x_j,
// fitted by Ceres to every successful evaluation's mean, each weighted by the DEM's own scatter
// there (the standard error of the mean; floored at 1 % of the target's uncertainty so that a
// seedless scene does not weigh infinitely). With fewer points than the full quadratic's
// 1 + n + n (n + 1) / 2 coefficients, the cross terms are left out (1 + 2 n); with fewer than
// that, a weak ridge (1e-3 of the data's scale) keeps the curvature terms finite.
//
// The surrogate objective J_s(x) = sum_t w_t ((s_t(x) - v_t) / u_t)^2 is minimised over the
// cube by NLopt (BOBYQA from the best evaluation and from the cube's centre) to propose the next
// point. At the best point, its Hessian gives the parameters' covariance, 2 H^-1 (J is a
// chi-square: a rise of 1 is one standard deviation), and the per-target slopes the local
// sensitivities.
#pragma once

#include <vector>

#include "calibrate/problem.hpp"

namespace rocklab::calibrate {

class Quadratic {
 public:
  Quadratic() = default;
  Quadratic(int dims, bool cross) : n_(dims), cross_(cross), c_(Terms(dims, cross), 0.0) {}
  static int Terms(int dims, bool cross) {
    return 1 + 2 * dims + (cross ? dims * (dims - 1) / 2 : 0);
  }
  // The basis at x: 1, x_i, x_i^2, then x_i x_j (i < j) with cross terms.
  std::vector<double> Basis(const std::vector<double>& x) const;
  double Value(const std::vector<double>& x) const;
  std::vector<double> Gradient(const std::vector<double>& x) const;
  std::vector<std::vector<double>> Hessian() const;  // constant for a quadratic
  std::vector<double>& coefficients() { return c_; }
  const std::vector<double>& coefficients() const { return c_; }
  int dims() const { return n_; }
  bool cross() const { return cross_; }

 private:
  int n_ = 0;
  bool cross_ = false;
  std::vector<double> c_;
};

// Weighted least squares by Ceres: minimises sum ((q(x_k) - y_k) / sigma_k)^2 (+ the ridge).
Quadratic FitQuadratic(const std::vector<std::vector<double>>& x, const std::vector<double>& y,
                       const std::vector<double>& sigma);

struct Surrogate {
  std::vector<Quadratic> targets;  // one per target
  double Objective(const std::vector<Target>& t, const std::vector<double>& x) const;
};

// The surrogate of the successful evaluations (at least 2 needed).
Surrogate FitSurrogate(const std::vector<Evaluation>& evaluations,
                       const std::vector<Target>& targets, int realisations);

// The surrogate's minimum over the box [lo, hi] (inside the cube), from `start` and the box's
// centre.
std::vector<double> MinimiseSurrogate(const Surrogate& s, const std::vector<Target>& targets,
                                      const std::vector<double>& start,
                                      const std::vector<double>& lo, const std::vector<double>& hi);

// The successful evaluations nearest `at`, at most `count` of them.
std::vector<Evaluation> Nearest(const std::vector<Evaluation>& evaluations,
                                const std::vector<double>& at, std::size_t count);

struct Uncertainty {
  std::vector<double> sd;         // per parameter, in its units (NaN: not determined)
  std::vector<double> low, high;  // best -+ 1.96 sd (log parameters: in ln value)
  std::vector<std::vector<double>>
      sensitivity;  // [target][parameter]: d ln s_t / d ln p (linear: d s / d p times p / s)
};

// From the surrogate's curvature and slopes at `best` (unit coordinates).
Uncertainty UncertaintyAt(const Surrogate& s, const std::vector<Target>& targets,
                          const std::vector<Parameter>& parameters,
                          const std::vector<double>& best);

}  // namespace rocklab::calibrate
