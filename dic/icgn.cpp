#include "dic/icgn.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"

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
    case PointStatus::kLost:
      return "lost when the reference moved";
    case PointStatus::kInconsistent:
      return "inconsistent with its neighbours or the frame's correlation";
    case PointStatus::kNotReached:
      break;
  }
  return "not reached";
}

Warp Recentred(const Warp& w, double dx, double dy) {
  Warp q = w;
  q.u =
      w.u + w.ux * dx + w.uy * dy + 0.5 * w.uxx * dx * dx + w.uxy * dx * dy + 0.5 * w.uyy * dy * dy;
  q.v =
      w.v + w.vx * dx + w.vy * dy + 0.5 * w.vxx * dx * dx + w.vxy * dx * dy + 0.5 * w.vyy * dy * dy;
  q.ux = w.ux + w.uxx * dx + w.uxy * dy;
  q.uy = w.uy + w.uxy * dx + w.uyy * dy;
  q.vx = w.vx + w.vxx * dx + w.vxy * dy;
  q.vy = w.vy + w.vxy * dx + w.vyy * dy;
  return q;
}

namespace {

// The parameter vector: kOrder 1 [u ux uy v vx vy]; kOrder 2 [u ux uy uxx uxy uyy v vx ...].
template <int kOrder>
constexpr int kParams = kOrder == 1 ? 6 : 12;

// A quadratic c + x xi + y eta + xx xi^2 + xy xi eta + yy eta^2 in monomial coefficients.
struct Quadratic {
  double c = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0;
  Quadratic operator-(const Quadratic& o) const {
    return {c - o.c, x - o.x, y - o.y, xx - o.xx, xy - o.xy, yy - o.yy};
  }
};

// The product of a linear (c + x xi + y eta) and a quadratic, truncated to degree two.
Quadratic TruncatedProduct(double c, double x, double y, const Quadratic& q) {
  return {c * q.c,
          c * q.x + x * q.c,
          c * q.y + y * q.c,
          c * q.xx + x * q.x,
          c * q.xy + x * q.y + y * q.x,
          c * q.yy + y * q.y};
}

Quadratic U(const Warp& w) { return {w.u, w.ux, w.uy, 0.5 * w.uxx, w.uxy, 0.5 * w.uyy}; }
Quadratic V(const Warp& w) { return {w.v, w.vx, w.vy, 0.5 * w.vxx, w.vxy, 0.5 * w.vyy}; }

// W(p) o W(d)^-1. Affine: exact, with the maps as 3x3 matrices. Quadratic: to first order in
// d, W(d)^-1(xi) = xi - D(xi), so the new displacement is P - D - grad P . D truncated to
// degree two; IC-GN converges to d = 0, where this is exact.
template <int kOrder>
Warp Compose(const Warp& p, const double* d) {
  Warp q;
  if constexpr (kOrder == 1) {
    const double a11 = 1 + d[1], a12 = d[2], a21 = d[4], a22 = 1 + d[5];
    const double det = a11 * a22 - a12 * a21;
    const double i11 = a22 / det, i12 = -a12 / det, i21 = -a21 / det, i22 = a11 / det;
    const double it1 = -(i11 * d[0] + i12 * d[3]), it2 = -(i21 * d[0] + i22 * d[3]);
    const double m11 = 1 + p.ux, m12 = p.uy, m21 = p.vx, m22 = 1 + p.vy;
    q.ux = m11 * i11 + m12 * i21 - 1;
    q.uy = m11 * i12 + m12 * i22;
    q.u = m11 * it1 + m12 * it2 + p.u;
    q.vx = m21 * i11 + m22 * i21;
    q.vy = m21 * i12 + m22 * i22 - 1;
    q.v = m21 * it1 + m22 * it2 + p.v;
  } else {
    Warp dw;
    dw.u = d[0], dw.ux = d[1], dw.uy = d[2], dw.uxx = d[3], dw.uxy = d[4], dw.uyy = d[5];
    dw.v = d[6], dw.vx = d[7], dw.vy = d[8], dw.vxx = d[9], dw.vxy = d[10], dw.vyy = d[11];
    const Quadratic du = U(dw), dv = V(dw);
    const Quadratic nu = U(p) - du - TruncatedProduct(p.ux, p.uxx, p.uxy, du) -
                         TruncatedProduct(p.uy, p.uxy, p.uyy, dv);
    const Quadratic nv = V(p) - dv - TruncatedProduct(p.vx, p.vxx, p.vxy, du) -
                         TruncatedProduct(p.vy, p.vxy, p.vyy, dv);
    q.u = nu.c, q.ux = nu.x, q.uy = nu.y, q.uxx = 2 * nu.xx, q.uxy = nu.xy, q.uyy = 2 * nu.yy;
    q.v = nv.c, q.vx = nv.x, q.vy = nv.y, q.vxx = 2 * nv.xx, q.vxy = nv.xy, q.vyy = 2 * nv.yy;
  }
  return q;
}

// One subset row dy of the warped positions: x = bx + sx dx + qx dx^2, likewise y.
struct Row {
  double bx, sx, qx, by, sy, qy;
};

template <int kOrder>
Row RowOf(const Warp& p, int x0, int y0, int dy) {
  Row row{x0 + p.u + p.uy * dy, 1 + p.ux, 0.0, y0 + dy + p.v + p.vy * dy, p.vx, 0.0};
  if constexpr (kOrder == 2) {
    row.bx += 0.5 * p.uyy * dy * dy;
    row.by += 0.5 * p.vyy * dy * dy;
    row.sx += p.uxy * dy;
    row.sy += p.vxy * dy;
    row.qx = 0.5 * p.uxx;
    row.qy = 0.5 * p.vxx;
  }
  return row;
}

// Whether b + s t + q t^2 stays within [0, hi] for t in [-r, r].
bool InRange(double b, double s, double q, int r, double hi) {
  const double a = b - s * r + q * r * r, c = b + s * r + q * r * r;
  double lo_v = std::min(a, c), hi_v = std::max(a, c);
  if (q != 0.0) {
    const double t = -s / (2 * q);
    if (t > -r && t < r) {
      const double m = b + s * t + q * t * t;
      lo_v = std::min(lo_v, m);
      hi_v = std::max(hi_v, m);
    }
  }
  return lo_v >= 0.0 && hi_v <= hi;
}

}  // namespace

ReferenceFrame::ReferenceFrame(const Image& image, const Interpolator& spline)
    : width_(image.width), height_(image.height) {
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  f_.resize(n);
  gx_.resize(n);
  gy_.resize(n);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const std::size_t k = Index(x, y);
      f_[k] = image.at(x, y);
      spline.ValueGradient(x, y, gx_[k], gy_[k]);
    }
  }
}

ReferenceSubset::ReferenceSubset(const ReferenceFrame& reference, const IcgnOptions& options)
    : ref_(reference), o_(options) {
  const std::size_t n =
      static_cast<std::size_t>(2 * o_.subset_radius + 1) * (2 * o_.subset_radius + 1);
  f_.resize(n);
  gx_.resize(n);
  gy_.resize(n);
  g_.resize(n);
}

void ReferenceSubset::Reset(int x0, int y0) {
  x0_ = x0;
  y0_ = y0;
  status_ = PointStatus::kOk;
  const int r = o_.subset_radius;
  if (x0 - r < 0 || y0 - r < 0 || x0 + r >= ref_.width() || y0 + r >= ref_.height()) {
    status_ = PointStatus::kOutsideImage;
    return;
  }
  double mean = 0.0;
  std::size_t k = 0;
  for (int dy = -r; dy <= r; ++dy) {
    const std::size_t row = ref_.Index(x0 - r, y0 + dy);
    for (int i = 0; i <= 2 * r; ++i, ++k) {
      f_[k] = ref_.f()[row + i];
      gx_[k] = ref_.gx()[row + i];
      gy_[k] = ref_.gy()[row + i];
      mean += f_[k];
    }
  }
  const std::size_t n = f_.size();
  mean /= static_cast<double>(n);
  double ss = 0.0;
  for (auto& v : f_) {
    v -= mean;
    ss += v * v;
  }
  df_ = std::sqrt(ss);
  // Untextured: grey-level spread under a grey level per pixel.
  if (df_ < std::sqrt(static_cast<double>(n))) {
    status_ = PointStatus::kUntextured;
    return;
  }
  if (o_.shape_order == 2) {
    Prepare<2>();
  } else {
    Prepare<1>();
  }
}

// H = sum J J^T with J = (gx m, gy m) for the monomials m = (1, xi, eta[, xi^2/2, xi eta,
// eta^2/2]): three symmetric moment matrices of gx^2, gx gy and gy^2, then H^-1 by Cholesky (a
// Hessian that is not positive definite means no usable texture).
template <int kOrder>
void ReferenceSubset::Prepare() {
  constexpr int kM = kParams<kOrder> / 2;
  constexpr int kN = kParams<kOrder>;
  const int r = o_.subset_radius;
  // Row sums of gx^2, gx gy, gy^2 times dx^0..4, then spread over the powers of dy: the
  // moment sum_(dx, dy) w dx^a dy^b of each product w.
  constexpr int kPow = 2 * kOrder + 1;
  double mxx[kPow][kPow] = {}, mxy[kPow][kPow] = {}, myy[kPow][kPow] = {};
  const int side = 2 * r + 1;
  for (int dy = -r, k = 0; dy <= r; ++dy, k += side) {
    double sxx[kPow] = {}, sxy[kPow] = {}, syy[kPow] = {};
    for (int i = 0; i < side; ++i) {
      const double gx = gx_[static_cast<std::size_t>(k) + static_cast<std::size_t>(i)],
                   gy = gy_[static_cast<std::size_t>(k) + static_cast<std::size_t>(i)];
      const double xx = gx * gx, xy = gx * gy, yy = gy * gy;
      double pw = 1.0;
      for (int a = 0; a < kPow; ++a, pw *= i - r) {
        sxx[a] += xx * pw;
        sxy[a] += xy * pw;
        syy[a] += yy * pw;
      }
    }
    double pw = 1.0;
    for (int b = 0; b < kPow; ++b, pw *= dy) {
      for (int a = 0; a + b < kPow; ++a) {
        mxx[a][b] += sxx[a] * pw;
        mxy[a][b] += sxy[a] * pw;
        myy[a][b] += syy[a] * pw;
      }
    }
  }
  // Monomials m = (1, xi, eta, xi^2/2, xi eta, eta^2/2) as (power of xi, power of eta, factor).
  constexpr int kPx[6] = {0, 1, 0, 2, 1, 0}, kPy[6] = {0, 0, 1, 0, 1, 2};
  constexpr double kF[6] = {1, 1, 1, 0.5, 1, 0.5};
  double a[kM][kM], b[kM][kM], c[kM][kM];
  for (int i = 0; i < kM; ++i) {
    for (int j = 0; j < kM; ++j) {
      const int px = kPx[i] + kPx[j], py = kPy[i] + kPy[j];
      const double f = kF[i] * kF[j];
      a[i][j] = f * mxx[px][py];
      b[i][j] = f * mxy[px][py];
      c[i][j] = f * myy[px][py];
    }
  }
  Eigen::Matrix<double, kN, kN> h;
  for (int i = 0; i < kM; ++i) {
    for (int j = i; j < kM; ++j) {
      h(i, j) = h(j, i) = a[i][j];
      h(kM + i, kM + j) = h(kM + j, kM + i) = c[i][j];
      h(i, kM + j) = h(kM + j, i) = b[i][j];
      h(j, kM + i) = h(kM + i, j) = b[i][j];
    }
  }
  const Eigen::LLT<Eigen::Matrix<double, kN, kN>> llt(h);
  if (llt.info() != Eigen::Success) {
    status_ = PointStatus::kUntextured;
    return;
  }
  const Eigen::Matrix<double, kN, kN> inv = llt.solve(Eigen::Matrix<double, kN, kN>::Identity());
  if (!inv.allFinite()) {
    status_ = PointStatus::kUntextured;
    return;
  }
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j)
      h_inv_[static_cast<std::size_t>(i) * std::size_t{kN} + static_cast<std::size_t>(j)] =
          inv(i, j);
  }
}

IcgnResult ReferenceSubset::Match(const Interpolator& target, const Warp& initial) {
  // One dispatch per subset: the per-pixel loop runs on the concrete (final) spline type.
  const bool quadratic = o_.shape_order == 2;
  if (const auto* s = dynamic_cast<const BSpline3*>(&target)) {
    return quadratic ? MatchWith<2>(*s, initial) : MatchWith<1>(*s, initial);
  }
  if (const auto* s = dynamic_cast<const BSpline5*>(&target)) {
    return quadratic ? MatchWith<2>(*s, initial) : MatchWith<1>(*s, initial);
  }
  if (const auto* s = dynamic_cast<const Bicubic*>(&target)) {
    return quadratic ? MatchWith<2>(*s, initial) : MatchWith<1>(*s, initial);
  }
  if (const auto* s = dynamic_cast<const Bilinear*>(&target)) {
    return quadratic ? MatchWith<2>(*s, initial) : MatchWith<1>(*s, initial);
  }
  ROCKLAB_CHECK(false, "IC-GN: unknown interpolator type");
  return {};
}

// The warped subset must lie inside the target: per row, x and y are quadratics in dx (lines for
// the affine warp), whose extremes are at the row's ends or the vertex.
template <int kOrder>
[[gnu::always_inline]] inline bool ReferenceSubset::WarpedInside(const Warp& p, double width,
                                                                 double height) const {
  const int r = o_.subset_radius;
  for (int dy = -r; dy <= r; ++dy) {
    const Row row = RowOf<kOrder>(p, x0_, y0_, dy);
    if (!InRange(row.bx, row.sx, row.qx, r, width) || !InRange(row.by, row.sy, row.qy, r, height))
      return false;
  }
  return true;
}

// The target at the warped points into g_; returns their mean.
template <int kOrder, class Spline>
[[gnu::always_inline]] inline double ReferenceSubset::SampleTarget(const Spline& target,
                                                                   const Warp& p) {
  const int r = o_.subset_radius, side = 2 * r + 1;
  double sum = 0.0;
  double* g = g_.data();
  for (int dy = -r; dy <= r; ++dy, g += side) {
    const Row row = RowOf<kOrder>(p, x0_, y0_, dy);
#pragma omp simd reduction(+ : sum)
    for (int i = 0; i < side; ++i) {
      const double dx = i - r;
      double x = row.bx + row.sx * dx, y = row.by + row.sy * dx;
      if constexpr (kOrder == 2) {
        x += row.qx * dx * dx;
        y += row.qy * dx * dx;
      }
      const double v = target.ValueIn(x, y);
      g[i] = v;
      sum += v;
    }
  }
  return sum / static_cast<double>(g_.size());
}

// b = sum J e, accumulated per row over the powers of dx, then spread over the dy powers; returns
// the ZNSSD (not yet normalised by df^2).
template <int kOrder>
[[gnu::always_inline]] inline double ReferenceSubset::Residuals(double mean, double ratio,
                                                                double* b) const {
  constexpr int kM = kParams<kOrder> / 2;
  const int r = o_.subset_radius, side = 2 * r + 1;
  double znssd = 0.0;
  std::size_t k = 0;
  for (int dy = -r; dy <= r; ++dy, k += static_cast<std::size_t>(side)) {
    double p0 = 0, p1 = 0, p2 = 0, q0 = 0, q1 = 0, q2 = 0;
    const double* fr = f_.data() + k;
    const double* gr = g_.data() + k;
    const double* gxr = gx_.data() + k;
    const double* gyr = gy_.data() + k;
#pragma omp simd reduction(+ : znssd, p0, p1, p2, q0, q1, q2)
    for (int i = 0; i < side; ++i) {
      const double dx = i - r;
      const double e = fr[i] - ratio * (gr[i] - mean);
      znssd += e * e;
      const double pe = gxr[i] * e, qe = gyr[i] * e;
      p0 += pe;
      p1 += pe * dx;
      q0 += qe;
      q1 += qe * dx;
      if constexpr (kOrder == 2) {
        p2 += pe * dx * dx;
        q2 += qe * dx * dx;
      }
    }
    const double fy = dy;
    b[0] += p0;
    b[1] += p1;
    b[2] += p0 * fy;
    b[kM] += q0;
    b[kM + 1] += q1;
    b[kM + 2] += q0 * fy;
    if constexpr (kOrder == 2) {
      b[3] += 0.5 * p2;
      b[4] += p1 * fy;
      b[5] += 0.5 * p0 * fy * fy;
      b[kM + 3] += 0.5 * q2;
      b[kM + 4] += q1 * fy;
      b[kM + 5] += 0.5 * q0 * fy * fy;
    }
  }
  return znssd;
}

// d = -H^-1 b.
template <int kOrder>
[[gnu::always_inline]] inline void ReferenceSubset::Solve(const double* b, double* d) const {
  constexpr int kN = kParams<kOrder>;
  for (int a = 0; a < kN; ++a) {
    double s = 0;
    for (int c = 0; c < kN; ++c)
      s += h_inv_[static_cast<std::size_t>(a) * std::size_t{kN} + static_cast<std::size_t>(c)] *
           b[c];
    d[a] = -s;
  }
}

// |dp| in px at the subset's edge: gradient terms times r, second derivatives times r^2/2.
template <int kOrder>
double StepLength(const double* d, int r) {
  constexpr int kM = kParams<kOrder> / 2;
  double step2 = d[0] * d[0] + d[kM] * d[kM];
  for (int a = 1; a < 3; ++a) step2 += r * r * (d[a] * d[a] + d[kM + a] * d[kM + a]);
  if constexpr (kOrder == 2) {
    const double s2 = 0.25 * r * r * r * r;
    for (int a = 3; a < 6; ++a) step2 += s2 * (d[a] * d[a] + d[kM + a] * d[kM + a]);
  }
  return std::sqrt(step2);
}

template <int kOrder, class Spline>
IcgnResult ReferenceSubset::MatchWith(const Spline& target, const Warp& initial) {
  constexpr int kN = kParams<kOrder>;
  constexpr int kM = kN / 2;
  IcgnResult result;
  if (status_ != PointStatus::kOk) {
    result.status = status_;
    return result;
  }
  const auto n = static_cast<double>(g_.size());
  Warp p = initial;
  if constexpr (kOrder == 1) p.uxx = p.uxy = p.uyy = p.vxx = p.vxy = p.vyy = 0;
  const double w = target.width() - 1.0, hgt = target.height() - 1.0;
  for (int it = 1; it <= o_.max_iterations; ++it) {
    if (!WarpedInside<kOrder>(p, w, hgt)) {
      result.status = PointStatus::kOutsideImage;
      result.warp = p;
      return result;
    }
    const double mean = SampleTarget<kOrder>(target, p);
    double ss = 0.0;
#pragma omp simd reduction(+ : ss)
    for (std::size_t i = 0; i < g_.size(); ++i) ss += (g_[i] - mean) * (g_[i] - mean);
    const double dg = std::sqrt(ss);
    if (dg <= 0) {
      result.status = PointStatus::kUntextured;
      return result;
    }
    double b[kN] = {};
    const double znssd = Residuals<kOrder>(mean, df_ / dg, b) / (df_ * df_);
    double d[kN];
    Solve<kOrder>(b, d);
    p = Compose<kOrder>(p, d);
    result.iterations = it;
    result.zncc = 1.0 - 0.5 * znssd;
    if (StepLength<kOrder>(d, o_.subset_radius) < o_.tolerance) {
      result.warp = p;
      result.h_inv_u = h_inv_[0];
      result.h_inv_v = h_inv_[std::size_t{kM} * std::size_t{kN} + std::size_t{kM}];
      result.residual_variance = znssd * df_ * df_ / std::max(1.0, n - kN);
      result.status = result.zncc < o_.min_zncc ? PointStatus::kLowCorrelation : PointStatus::kOk;
      return result;
    }
  }
  result.warp = p;
  result.status = PointStatus::kNotConverged;
  return result;
}

}  // namespace rocklab::dic
