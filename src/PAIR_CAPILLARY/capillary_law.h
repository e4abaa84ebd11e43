/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Pure physics of a pendular liquid bridge between two spheres: no LAMMPS
   types, no state.  Every function here is a formula with a reference so
   that unit tests can call it directly (tests/unit/test_capillary_law.cpp).

   Notation (../doc/pair_granular_capillary.rst):
     gap    surface separation delta = |r_ij| - R_i - R_j  (negative = overlap)
     vn     relative normal velocity, positive when the gap closes
     R      geometric mean radius sqrt(R_i R_j)
     Rh     harmonic mean radius 2 R_i R_j / (R_i + R_j)   (R' in the docs)
------------------------------------------------------------------------- */

#ifndef CAPILLARY_LAW_H
#define CAPILLARY_LAW_H

#include <cmath>

namespace Capillary {

constexpr double PI = 3.14159265358979323846;

// Force prefactor kappa = 2 pi gamma_s cos(theta)  (Richefeu et al. 2006, eq. 2).
inline double kappa(double gamma_s, double theta_rad)
{
  return 2.0 * PI * gamma_s * std::cos(theta_rad);
}

inline double geometric_radius(double ri, double rj) { return std::sqrt(ri * rj); }

inline double harmonic_radius(double ri, double rj) { return 2.0 * ri * rj / (ri + rj); }

// Size ratio r >= 1.
inline double size_ratio(double ri, double rj) { return ri > rj ? ri / rj : rj / ri; }

// Size-ratio correction of the decay length, h(r) = r^(-1/2)  (Richefeu et al. 2006).
inline double size_factor(double r) { return 1.0 / std::sqrt(r); }

// Decay length lambda = c h(r) sqrt(V_b / R')  (Richefeu, El Youssoufi, Radjai,
// Phys. Rev. E 73, 051304, 2006, eq. 3).
inline double decay_length(double vbridge, double ri, double rj, double c)
{
  return c * size_factor(size_ratio(ri, rj)) * std::sqrt(vbridge / harmonic_radius(ri, rj));
}

// Rupture distance d_rupt = (1 + theta/2) V_b^(1/3), theta in radians
// (Lian, Thornton, Adams, J. Colloid Interface Sci. 161, 138, 1993).
inline double rupture_distance(double vbridge, double theta_rad)
{
  return (1.0 + 0.5 * theta_rad) * std::cbrt(vbridge);
}

// Magnitude of the attractive capillary force while a bridge exists
// (Richefeu et al. 2006, eq. 1): kappa R under overlap, kappa R exp(-gap/lambda)
// in the gap.  The bridge ends beyond d_rupt (rupture_distance): the engine judges
// that (capillary_kernel.h bridge_ruptured), not the law.
inline double capillary_force(double gap, double kap, double rgeo, double lambda)
{
  if (gap <= 0.0) return kap * rgeo;
  return kap * rgeo * std::exp(-gap / lambda);
}

// Viscous lubrication force between two spheres, Reynolds' thin-film law with an
// asperity cut-off delta0 that holds it finite at and inside contact:
//   f = 3/2 pi R^2 eta vn / (gap + delta0) for gap > 0, and / delta0 for gap <= 0.
// Positive (repulsive) when the gap closes (vn > 0).
inline double lubrication_coeff(double gap, double eta, double rgeo, double delta0)
{
  const double h = (gap > 0.0 ? gap : 0.0) + delta0;
  return 1.5 * PI * rgeo * rgeo * eta / h;
}


// Bound on the lubrication dashpot coefficient that keeps its explicit update
// stable and non-reversing (CAPILLARY's treatment of stiff lubrication, see the
// pair doc): c <= m_eff / (Z dt), with m_eff the pair's reduced mass and Z the
// larger bridge count of the two atoms.  Then for every atom i the dashpots on it
// satisfy sum_j c_ij dt / m_i <= 1, so the largest eigenvalue of dt M^-1 C is at
// most 2 (Gershgorin) and one step cannot reverse a pair's normal velocity.
inline double lubrication_bound(double meff, double dt, int nbridges)
{
  if (dt <= 0.0) return HUGE_VAL;
  return meff / (dt * (nbridges > 1 ? nbridges : 1));
}

// Share of a bridge volume carried by (or returned to) particle i: proportional
// to its radius (the study's redistribution rule, SPEC section 2).
inline double liquid_share(double vbridge, double ri, double rj)
{
  return vbridge * ri / (ri + rj);
}

// Critical time step of velocity Verlet for a linear spring-dashpot on a
// reduced mass m: dt_c = (2/omega0) (sqrt(1 + zeta^2) - zeta),
// omega0 = sqrt(k/m), zeta = gamma / (2 sqrt(k m)).
inline double critical_step_contact(double k, double gamma, double meff)
{
  if (k <= 0.0 || meff <= 0.0) return HUGE_VAL;
  const double w0 = std::sqrt(k / meff);
  const double zeta = gamma / (2.0 * std::sqrt(k * meff));
  return 2.0 / w0 * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

// Critical time step of an explicit update of a pure dashpot c on a reduced
// mass m (the velocity must not overshoot zero): dt_c = 2 m / c.
inline double critical_step_dashpot(double c, double meff)
{
  if (c <= 0.0) return HUGE_VAL;
  return 2.0 * meff / c;
}

}    // namespace Capillary

#endif
