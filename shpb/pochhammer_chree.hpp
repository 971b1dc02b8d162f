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

// The first mode's cross-section at normalised frequency x and phase velocity v (Tyas and Pope
// 2005, from the mode shape of Davies 1948): M1 = the section's mean axial strain over the
// surface strain a gauge reads, M2 = the section's mean axial stress over E x its mean strain.
// The force a surface strain eps_s carries is E A M1 M2 eps_s; both tend to 1 at low frequency.
struct ModeFactors {
  double mean_per_surface = 1.0;   // M1
  double stress_per_strain = 1.0;  // M2
  double Force() const { return mean_per_surface * stress_per_strain; }
};
ModeFactors PochhammerFactors(double x, double v, double nu);

// The mode at radius r / a: its axial strain and axial stress over E, both over the surface's
// axial strain (the closed forms behind PochhammerFactors, for checking them by quadrature).
struct ModeSection {
  double strain = 1.0;
  double stress = 1.0;
};
ModeSection PochhammerSection(double x, double v, double nu, double r);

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
  // M1 M2 at x (PochhammerFactors on the branch), up to force_cutoff(): the frequency where it
  // first reaches kMaxForceFactor, short of the surface strain's node (near x = 0.28 for
  // nu = 0.29) where M1 diverges and a correction would only amplify noise.
  static constexpr double kMaxForceFactor = 1.25;
  double ForceFactor(double x) const;
  double force_cutoff() const { return force_cutoff_; }

 private:
  double nu_;
  double x_max_;
  double dx_;
  std::vector<double> v_;
  std::vector<double> force_;
  double force_cutoff_ = 0.0;
};

}  // namespace rocklab::shpb
