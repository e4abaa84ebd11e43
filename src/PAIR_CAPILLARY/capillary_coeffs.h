/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   The liquid coefficients of one type pair, as one record: what pair_coeff
   gave (surface tension, contact angle, bridge volume, decay prefactor,
   lubrication) and the constants derived from it once (kappa, d_rupt).
   Shared by every pair style on the bridge engine; no LAMMPS types.
------------------------------------------------------------------------- */

#ifndef CAPILLARY_COEFFS_H
#define CAPILLARY_COEFFS_H

#include "capillary_law.h"

namespace Capillary {

// capillary laws (pair_coeff ... model NAME)
enum Model { RICHEFEU = 0, WILLETT, RABINOVICH, YOUNG_LAPLACE };

struct LiquidCoeff {
  int set = 0;          // 1 if pair_coeff gave liquid keywords for this pair
  int cap = 0;          // capillary force on
  int lub = 0;          // lubrication on (viscosity > 0)
  int model = RICHEFEU;
  double gamma_s = 0.0, theta = 0.0;    // surface tension, contact angle (rad)
  double vbridge = 0.0;                 // volume of a new bridge
  double cdecay = 0.9;                  // prefactor c of the decay length
  double eta = 0.0, delta0 = 0.0;       // viscosity, asperity length
  double kappa = 0.0;                   // 2 pi gamma cos(theta)  (Richefeu et al. eq. 2)
  double drupt = 0.0;                   // Lian rupture distance of a new bridge

  // fill the derived constants from the given ones
  void derive()
  {
    kappa = Capillary::kappa(gamma_s, theta);
    drupt = cap ? rupture_distance(vbridge, theta) : 0.0;
  }
  // the same liquid (mixing: a pair i,j not set inherits only if i,i and j,j agree)
  bool same_liquid(const LiquidCoeff &o) const
  {
    return cap == o.cap && lub == o.lub && model == o.model && gamma_s == o.gamma_s &&
        theta == o.theta && vbridge == o.vbridge && cdecay == o.cdecay && eta == o.eta &&
        delta0 == o.delta0;
  }
};

}    // namespace Capillary

#endif
