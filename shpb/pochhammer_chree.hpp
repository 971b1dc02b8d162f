// First longitudinal mode of an elastic cylinder (Pochhammer 1876, Chree 1889).
//
// The frequency equation of a solid bar of radius a (Graff, "Wave motion in elastic solids",
// eq. 8.1.37), with p^2 = w^2/cL^2 - k^2 and q^2 = w^2/cS^2 - k^2:
//   (2p/a)(q^2 + k^2) J1(pa) J1(qa) - (q^2 - k^2)^2 J0(pa) J1(qa) - 4 k^2 p q J1(pa) J0(qa) = 0.
// Divided by q and written with C0(P) = J0(sqrt(P) a) and S1(P) = J1(sqrt(P) a)/sqrt(P) (their
// modified-Bessel forms I0, I1 for P < 0), it is real for every frequency, which lets one
// branch be traced by continuation from c_p = c0 at zero frequency. Velocities are in units of
// the bar wave speed c0 = sqrt(E/rho); frequencies as f a / c0. The speeds cL and cS follow
// from Poisson's ratio alone: cS/c0 = 1/sqrt(2(1+nu)), cL/c0 = sqrt((1-nu)/((1+nu)(1-2nu))).
#pragma once

#include <memory>
#include <vector>

namespace rocklab::shpb {

// The frequency-equation residual at normalised frequency x = f a / c0 and phase velocity
// v = c_p / c0, for Poisson's ratio nu.
double PochhammerResidual(double x, double v, double nu);

// c_p / c0 of the first mode, tabulated once for a Poisson ratio and interpolated.
class PhaseVelocityTable {
 public:
  // Traces the first branch on [0, x_max] in steps of dx (about 0.1 s for the defaults).
  explicit PhaseVelocityTable(double nu, double x_max = 4.0, double dx = 0.002);
  // The default table for `nu`, built once per process and shared (thread-safe).
  static std::shared_ptr<const PhaseVelocityTable> Shared(double nu);
  // c_p / c0 at x = f a / c0; beyond x_max the last (Rayleigh-like) value holds.
  double operator()(double x) const;
  double nu() const { return nu_; }
  double x_max() const { return x_max_; }
  // The smallest tabulated c_p / c0 (the slowest component, which lags most).
  double min() const;

 private:
  double nu_;
  double x_max_;
  double dx_;
  std::vector<double> v_;
};

}  // namespace rocklab::shpb
