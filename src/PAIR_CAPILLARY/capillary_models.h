/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Closed-form capillary-bridge laws other than the default exponential law
   of Richefeu et al. (capillary_law.h).  Pure functions, no LAMMPS types,
   no state; unit-tested in tests/unit/test_capillary_models.cpp.

   Common conventions of every law here:
     - the result is the magnitude of the attractive force (>= 0);
     - gap <= 0 (contact or overlap) gives the value at gap = 0;
     - the force is not cut off at rupture here: the pair style keeps a bridge
       until gap > d_rupt = (1 + theta/2) V^(1/3) (Lian et al. 1993,
       capillary_law.h rupture_distance) for every law, so that a bridge lives
       over the same gaps whichever law gives its force.
     - unequal spheres enter through the harmonic mean radius
       R' = 2 R_i R_j / (R_i + R_j) (Derjaguin approximation), as both papers
       propose; R' = R for equal spheres.
------------------------------------------------------------------------- */

#ifndef CAPILLARY_MODELS_H
#define CAPILLARY_MODELS_H

#include "capillary_law.h"

#include <cmath>

namespace Capillary {

// Willett, Adams, Johnson and Seville, Langmuir 16, 9396 (2000): the simple
// closed-form approximation of their numerical Young-Laplace forces (their
// eq. 12 as usually cited),
//   F = 2 pi gamma R cos(theta) / (1 + 2.1 S* + 10.0 S*^2),  S* = (S/2) sqrt(R/V),
// S the surface separation, R = R' for unequal spheres.  kap = 2 pi gamma cos(theta).
inline double willett_force(double gap, double kap, double rh, double vbridge)
{
  if (gap <= 0.0) return kap * rh;
  const double ss = 0.5 * gap * std::sqrt(rh / vbridge);
  return kap * rh / (1.0 + ss * (2.1 + 10.0 * ss));
}

// Rabinovich, Esayanur and Moudgil, Langmuir 21, 10992 (2005): immersion
// depth of the sphere in the bridge at separation H for volume V (their
// expression for d_sp from the volume of the bridge between two spheres in the
// Derjaguin approximation),
//   d_sp = (H/2) (-1 + sqrt(1 + 2V / (pi R H^2))),
// written here in the equivalent form d_sp = (sqrt(H^2 + a) - H)/2, a = 2V/(pi R),
// which has no cancellation or overflow as H -> 0 (d_sp(0) = sqrt(V/(2 pi R))).
inline double rabinovich_immersion(double gap, double rh, double vbridge)
{
  const double h = gap > 0.0 ? gap : 0.0;
  const double a = 2.0 * vbridge / (PI * rh);
  return 0.5 * a / (std::sqrt(h * h + a) + h);
}

// Rabinovich et al. (2005) force between two spheres with a fixed-volume bridge
// at separation H (their total-force expression: Laplace-pressure term plus the
// surface-tension term at the contact line),
//   F = 2 pi gamma R cos(theta) / (1 + H/(2 d_sp)) + 2 pi gamma R sin(alpha) sin(theta + alpha),
// alpha the half-filling angle, alpha^2 = (H/R) (-1 + sqrt(1 + 2V/(pi R H^2))) = 2 d_sp / R.
inline double rabinovich_force(double gap, double gamma_s, double theta_rad, double rh,
                               double vbridge)
{
  const double h = gap > 0.0 ? gap : 0.0;
  const double dsp = rabinovich_immersion(h, rh, vbridge);
  const double alpha = std::sqrt(2.0 * dsp / rh);
  const double tpg = 2.0 * PI * gamma_s * rh;
  return tpg * std::cos(theta_rad) / (1.0 + h / (2.0 * dsp)) +
      tpg * std::sin(alpha) * std::sin(theta_rad + alpha);
}

}    // namespace Capillary

#endif
