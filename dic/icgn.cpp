#include "dic/icgn.hpp"

#include <cmath>

#include <opencv2/core.hpp>

namespace rocklab::dic {

const char* ToString(PointStatus s) {
  switch (s) {
    case PointStatus::kOk:
      return "ok";
    case PointStatus::kUntextured:
      return "untextured subset";
    case PointStatus::kOutsideImage:
      return "subset leaves the image";
    case PointStatus::kNotConverged:
      return "IC-GN did not converge";
    case PointStatus::kLowCorrelation:
      return "correlation below min_zncc";
    case PointStatus::kNotReached:
      break;
  }
  return "not reached";
}

ReferenceSubset::ReferenceSubset(const Image& reference, const Interpolator& spline, int x0, int y0,
                                 const IcgnOptions& options)
    : reference_(reference), spline_(spline), o_(options), x0_(x0), y0_(y0) {
  const std::size_t n = static_cast<std::size_t>(2 * o_.subset_radius + 1) * (2 * o_.subset_radius + 1);
  f_.resize(n);
  j_.resize(n);
  g_.resize(n);
  grad_.resize(n);
  Reset(x0, y0);
}

void ReferenceSubset::Reset(int x0, int y0) {
  const Image& reference = reference_;
  const Interpolator& spline = spline_;
  x0_ = x0;
  y0_ = y0;
  status_ = PointStatus::kOk;
  const int r = o_.subset_radius;
  const std::size_t n = f_.size();
  if (x0 - r < 0 || y0 - r < 0 || x0 + r >= reference.width || y0 + r >= reference.height) {
    status_ = PointStatus::kOutsideImage;
    return;
  }
  double mean = 0.0;
  std::size_t k = 0;
  auto& grad = grad_;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx, ++k) {
      double gx = 0, gy = 0;
      spline.ValueGradient(x0 + dx, y0 + dy, gx, gy);
      f_[k] = reference.at(x0 + dx, y0 + dy);
      grad[k] = {gx, gy};
      mean += f_[k];
    }
  }
  mean /= static_cast<double>(n);
  double ss = 0.0;
  for (auto& v : f_) {
    v -= mean;
    ss += v * v;
  }
  df_ = std::sqrt(ss);
  cv::Matx<double, 6, 6> h = cv::Matx<double, 6, 6>::zeros();
  k = 0;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx, ++k) {
      const double gx = grad[k][0], gy = grad[k][1];
      j_[k] = {gx, gx * dx, gx * dy, gy, gy * dx, gy * dy};
      for (int a = 0; a < 6; ++a) {
        for (int b = 0; b < 6; ++b) h(a, b) += j_[k][a] * j_[k][b];
      }
    }
  }
  // Untextured: grey-level spread under a grey level per pixel, or a singular Hessian.
  if (df_ < std::sqrt(static_cast<double>(n)) * 1.0) {
    status_ = PointStatus::kUntextured;
    return;
  }
  cv::Matx<double, 6, 6> inv;
  if (cv::invert(h, inv, cv::DECOMP_CHOLESKY) == 0) {
    status_ = PointStatus::kUntextured;
    return;
  }
  for (int a = 0; a < 6; ++a) {
    for (int b = 0; b < 6; ++b) h_inv_[static_cast<std::size_t>(a * 6 + b)] = inv(a, b);
  }
}

IcgnResult ReferenceSubset::Match(const Interpolator& target, const Warp& initial) {
  // One dispatch per subset: the per-pixel loop runs on the concrete (final) spline type.
  if (const auto* cubic = dynamic_cast<const BSpline3*>(&target)) return MatchWith(*cubic, initial);
  if (const auto* quintic = dynamic_cast<const BSpline5*>(&target)) return MatchWith(*quintic, initial);
  if (const auto* bicubic = dynamic_cast<const Bicubic*>(&target)) return MatchWith(*bicubic, initial);
  if (const auto* bilinear = dynamic_cast<const Bilinear*>(&target)) return MatchWith(*bilinear, initial);
  return MatchWith(target, initial);
}

template <class Spline>
IcgnResult ReferenceSubset::MatchWith(const Spline& target, const Warp& initial) {
  IcgnResult result;
  if (status_ != PointStatus::kOk) {
    result.status = status_;
    return result;
  }
  const int r = o_.subset_radius;
  Warp p = initial;
  const double w = target.width() - 1.0, hgt = target.height() - 1.0;
  for (int it = 1; it <= o_.max_iterations; ++it) {
    // Target at the warped points.
    double mean = 0.0;
    std::size_t k = 0;
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx, ++k) {
        const double x = x0_ + dx + p.u + p.ux * dx + p.uy * dy;
        const double y = y0_ + dy + p.v + p.vx * dx + p.vy * dy;
        if (x < 0 || y < 0 || x > w || y > hgt) {
          result.status = PointStatus::kOutsideImage;
          result.warp = p;
          return result;
        }
        g_[k] = target.Value(x, y);
        mean += g_[k];
      }
    }
    mean /= static_cast<double>(g_.size());
    double ss = 0.0;
    for (auto& v : g_) {
      v -= mean;
      ss += v * v;
    }
    const double dg = std::sqrt(ss);
    if (dg <= 0) {
      result.status = PointStatus::kUntextured;
      return result;
    }
    const double ratio = df_ / dg;
    double b[6] = {0, 0, 0, 0, 0, 0};
    double znssd = 0.0;
    for (std::size_t i = 0; i < g_.size(); ++i) {
      const double e = f_[i] - ratio * g_[i];
      znssd += e * e;
      for (int a = 0; a < 6; ++a) b[a] += j_[i][static_cast<std::size_t>(a)] * e;
    }
    znssd /= df_ * df_;
    double d[6];
    for (int a = 0; a < 6; ++a) {
      double s = 0;
      for (int c = 0; c < 6; ++c) s += h_inv_[static_cast<std::size_t>(a * 6 + c)] * b[c];
      d[a] = -s;
    }
    // W(p) <- W(p) o W(dp)^-1, with the affine maps as 3x3 matrices.
    const double a11 = 1 + d[1], a12 = d[2], a21 = d[4], a22 = 1 + d[5];
    const double det = a11 * a22 - a12 * a21;
    const double i11 = a22 / det, i12 = -a12 / det, i21 = -a21 / det, i22 = a11 / det;
    const double it1 = -(i11 * d[0] + i12 * d[3]), it2 = -(i21 * d[0] + i22 * d[3]);
    const double m11 = 1 + p.ux, m12 = p.uy, m21 = p.vx, m22 = 1 + p.vy;
    Warp q;
    q.ux = m11 * i11 + m12 * i21 - 1;
    q.uy = m11 * i12 + m12 * i22;
    q.u = m11 * it1 + m12 * it2 + p.u;
    q.vx = m21 * i11 + m22 * i21;
    q.vy = m21 * i12 + m22 * i22 - 1;
    q.v = m21 * it1 + m22 * it2 + p.v;
    p = q;
    result.iterations = it;
    result.zncc = 1.0 - 0.5 * znssd;
    const double step = std::sqrt(d[0] * d[0] + d[3] * d[3] +
                                  r * r * (d[1] * d[1] + d[2] * d[2] + d[4] * d[4] + d[5] * d[5]));
    if (step < o_.tolerance) {
      result.warp = p;
      result.status = result.zncc < o_.min_zncc ? PointStatus::kLowCorrelation : PointStatus::kOk;
      return result;
    }
  }
  result.warp = p;
  result.status = PointStatus::kNotConverged;
  return result;
}

}  // namespace rocklab::dic
