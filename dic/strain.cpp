#include "dic/strain.hpp"

#include <cmath>

namespace rocklab::dic {

std::array<double, 3> StrainOf(double ux, double uy, double vx, double vy, StrainMeasure measure) {
  if (measure == StrainMeasure::kEngineering) return {ux, vy, 0.5 * (uy + vx)};
  const double a = (1 + ux) * (1 + ux) + vx * vx, d = uy * uy + (1 + vy) * (1 + vy),
               b = (1 + ux) * uy + vx * (1 + vy);  // C = F^T F
  if (measure == StrainMeasure::kGreenLagrange) return {0.5 * (a - 1), 0.5 * (d - 1), 0.5 * b};
  // ln(C) / 2 by Sylvester's formula over C's eigenvalues l1 > l2; near-equal ones to first order.
  const double m = 0.5 * (a + d), r = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  if (r < 1e-12 * m)
    return {0.5 * std::log(m) + 0.5 * (a - m) / m, 0.5 * std::log(m) + 0.5 * (d - m) / m,
            0.5 * b / m};
  const double l1 = m + r, l2 = m - r, f1 = 0.5 * std::log(l1), f2 = 0.5 * std::log(l2);
  const auto f = [&](double c_ij, double delta) {
    return (f1 * (c_ij - l2 * delta) - f2 * (c_ij - l1 * delta)) / (l1 - l2);
  };
  return {f(a, 1.0), f(d, 1.0), f(b, 0.0)};
}

StrainField LocalStrain(int cols, int rows, double step, const std::vector<double>& u,
                        const std::vector<double>& v, const std::vector<std::uint8_t>& valid,
                        int window, StrainMeasure measure) {
  const std::size_t n = static_cast<std::size_t>(cols) * rows;
  StrainField s;
  s.exx.assign(n, 0.0);
  s.eyy.assign(n, 0.0);
  s.exy.assign(n, 0.0);
  s.e1.assign(n, 0.0);
  s.e2.assign(n, 0.0);
  s.valid.assign(n, 0);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * cols + i;
      if (!valid[k]) continue;
      // Normal equations of the plane fit in local coordinates (x - x_i, y - y_j).
      double sxx = 0, sxy = 0, syy = 0, sx = 0, sy = 0, m = 0;
      double bu[3] = {0, 0, 0}, bv[3] = {0, 0, 0};
      for (int b = std::max(0, j - window); b <= std::min(rows - 1, j + window); ++b) {
        for (int a = std::max(0, i - window); a <= std::min(cols - 1, i + window); ++a) {
          const std::size_t q = static_cast<std::size_t>(b) * cols + a;
          if (!valid[q]) continue;
          const double x = (a - i) * step, y = (b - j) * step;
          m += 1;
          sx += x;
          sy += y;
          sxx += x * x;
          sxy += x * y;
          syy += y * y;
          bu[0] += u[q];
          bu[1] += x * u[q];
          bu[2] += y * u[q];
          bv[0] += v[q];
          bv[1] += x * v[q];
          bv[2] += y * v[q];
        }
      }
      if (m < 6) continue;
      // Solve [[m sx sy][sx sxx sxy][sy sxy syy]] [a b c] = rhs by Cramer's rule for b, c.
      const double det =
          m * (sxx * syy - sxy * sxy) - sx * (sx * syy - sxy * sy) + sy * (sx * sxy - sxx * sy);
      if (std::abs(det) < 1e-12) continue;
      const auto slopes = [&](const double r[3], double& gx, double& gy) {
        gx = (m * (r[1] * syy - sxy * r[2]) - r[0] * (sx * syy - sxy * sy) +
              sy * (sx * r[2] - r[1] * sy)) /
             det;
        gy = (m * (sxx * r[2] - r[1] * sxy) - sx * (sx * r[2] - r[1] * sy) +
              r[0] * (sx * sxy - sxx * sy)) /
             det;
      };
      double ux = 0, uy = 0, vx = 0, vy = 0;
      slopes(bu, ux, uy);
      slopes(bv, vx, vy);
      const std::array<double, 3> e = StrainOf(ux, uy, vx, vy, measure);
      s.exx[k] = e[0];
      s.eyy[k] = e[1];
      s.exy[k] = e[2];
      const double c = 0.5 * (s.exx[k] + s.eyy[k]);
      const double r =
          std::sqrt(0.25 * (s.exx[k] - s.eyy[k]) * (s.exx[k] - s.eyy[k]) + s.exy[k] * s.exy[k]);
      s.e1[k] = c + r;
      s.e2[k] = c - r;
      s.valid[k] = 1;
    }
  }
  return s;
}

}  // namespace rocklab::dic
