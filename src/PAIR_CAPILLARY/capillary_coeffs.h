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
// the volume of a new bridge (pair_coeff ... volume V_b | volume film F): fixed, or a
// fraction of the two films (capillary_liquid_rules.h)
enum VolumeRule { VOLUME_FIXED = 0, VOLUME_FILM };
// where a ruptured bridge's liquid goes (pair_coeff ... migration radii | bridges C)
enum MigrationRule { MIGRATE_RADII = 0, MIGRATE_BRIDGES };

struct LiquidCoeff {
  int set = 0;          // 1 if pair_coeff gave liquid keywords for this pair
  int cap = 0;          // capillary force on
  int lub = 0;          // lubrication on (viscosity > 0)
  int model = RICHEFEU;
  double gamma_s = 0.0, theta = 0.0;    // surface tension, contact angle (rad)
  double vbridge = 0.0;                 // volume of a new bridge (VOLUME_FIXED)
  int vrule = VOLUME_FIXED;
  double film = 0.0;                    // VOLUME_FILM: the fraction F of the two films
  double vmax = 0.0;                    // the most a bridge may hold (0: no cap given)
  int migration = MIGRATE_RADII;
  double cdist = 0.0;                   // MIGRATE_BRIDGES: the distribution coefficient
  // the largest volume a bridge of this pair can reach, what the ghost cut-off is sized
  // for: the cap if given, else V_b (fixed) or the implicit cap of a film pair
  double vreach = 0.0;
  // VOLUME_FILM without 'max': the implicit cap 2 F x L_max (set_film_bound), L_max the
  // largest free film at the first set-up with liquid; 0 until then
  double vcap_film = 0.0;
  double cdecay = 0.9;                  // prefactor c of the decay length
  double eta = 0.0, delta0 = 0.0;       // viscosity, asperity length
  double kappa = 0.0;                   // 2 pi gamma cos(theta)  (Richefeu et al. eq. 2)
  double drupt = 0.0;                   // Lian rupture distance of a new bridge (fixed V_b)
  double dreach = 0.0;                  // Lian rupture distance of vreach

  // fill the derived constants from the given ones
  void derive()
  {
    kappa = Capillary::kappa(gamma_s, theta);
    drupt = cap ? rupture_distance(vbridge, theta) : 0.0;
    if (vrule == VOLUME_FIXED) vreach = vmax > 0.0 ? vmax : vbridge;
    else if (vmax > 0.0) vreach = vmax;
    dreach = cap ? rupture_distance(vreach, theta) : 0.0;
  }
  // VOLUME_FILM without a cap: the implicit cap from the largest film L_max, a true
  // bound of every bridge of the pair (film_shares caps at it), so the reach is one too
  void set_film_bound(double lmax)
  {
    if (vrule != VOLUME_FILM || vmax > 0.0) return;
    vcap_film = vreach = 2.0 * film * lmax;
    dreach = cap ? rupture_distance(vreach, theta) : 0.0;
  }
  // the most a new film bridge of this pair may hold: 'max', else the implicit cap
  double film_cap() const { return vmax > 0.0 ? vmax : vcap_film; }
  // the same liquid (mixing: a pair i,j not set inherits only if i,i and j,j agree)
  bool same_liquid(const LiquidCoeff &o) const
  {
    return cap == o.cap && lub == o.lub && model == o.model && gamma_s == o.gamma_s &&
        theta == o.theta && vbridge == o.vbridge && cdecay == o.cdecay && eta == o.eta &&
        delta0 == o.delta0 && vrule == o.vrule && film == o.film && vmax == o.vmax &&
        migration == o.migration && cdist == o.cdist;
  }
};

}    // namespace Capillary

#endif
