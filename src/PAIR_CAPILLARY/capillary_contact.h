/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   The compiled contact kernel (issue 32): the dry contact force of one pair
   of spheres for the sub-model combinations users run most, one function per
   combination (template arguments), no virtual call.  The equations are those
   of LAMMPS's pair granular documentation (doc/src/pair_granular.rst):

     normal   hooke          F_ne = k delta
              hertz(/material)  F_ne = k a delta,  a = sqrt(delta R_eff)
              dmt            F_ne = k a delta - 4 pi gamma R_eff  (Derjaguin,
                             Muller, Toporov 1975); F_ncrit = |F_ne + 2 F_pulloff|
     damping  eta_n = damp (velocity), damp m_eff (mass_velocity),
              damp m_eff a (viscoelastic), damp sqrt(m_eff F_ne / delta)
              (tsuji, coeff_restitution: Tsuji et al. 1992; the coefficient
              from the restitution coefficient is LAMMPS's, read at init)
              F_n,damp = -eta_n v_n
     tangential  linear_nohistory  F_t = -min(mu F_ncrit, eta_t |v_t|) v_t/|v_t|
              linear_history    xi += v_t dt (xi first rotated into the tangent
                             plane, length kept), F_t = -k_t xi - eta_t v_t,
                             Coulomb cap mu F_ncrit with xi reset to match
              mindlin           the same with k_t a (Mindlin 1949)
              eta_t = x_gamma,t eta_n
     torque   -(R_i - delta/2) n x F_t on i, -(R_j - delta/2) n x F_t on j
     rolling  sds  (Luding 2008, Granular Matter 10, 235; the rolling velocity of
              Wang et al. 2015, Particuology 23, 49, eq. 31):
                             v_roll = R_eff (w_i - w_j) x n, xi_r += v_roll dt (xi_r
                             first rotated into the tangent plane, length kept),
                             F_roll = -k_roll xi_r - gamma_roll v_roll, capped at
                             mu_roll F_ncrit with xi_r reset to match;
                             torque R_eff n x F_roll on i, minus on j
     twisting marshall, sds  (Marshall 2009, J. Comput. Phys. 228, 1541, eqs. 29-34):
                             Omega_T = (w_i - w_j).n, xi_t += Omega_T dt,
                             M_t = -k_twist xi_t - gamma_twist Omega_T, capped at
                             mu_twist F_ncrit with xi_t reset to match; torque M_t n
                             on i, minus on j.  marshall: k_twist = k_t a^2/2,
                             gamma_twist = eta_t a^2/2, mu_twist = 2/3 a mu_t (eq. 32,
                             44); sds: the three given

   Results are bit-identical to LAMMPS's GranularModel path of the version the
   kernel was checked against (4 Jul 2026): the floating-point operations are
   done in the same order (tests/decks/test_kernel.py).  Pure C++, no LAMMPS
   types: the coefficients come in a ContactCoeffs record read at init
   (capillary_lammps_compat.cpp).
------------------------------------------------------------------------- */

#ifndef CAPILLARY_CONTACT_H
#define CAPILLARY_CONTACT_H

#include <cmath>

// the contact is inlined into the loop over pairs (GCC's heuristics left it a call)
#if defined(__GNUC__)
#define CAPILLARY_INLINE inline __attribute__((always_inline))
#define CAPILLARY_INLINE_LAMBDA __attribute__((always_inline))
#else
#define CAPILLARY_INLINE inline
#define CAPILLARY_INLINE_LAMBDA
#endif

namespace Capillary {
namespace Contact {

enum Normal { HOOKE = 0, HERTZ = 1, DMT = 2, NNORMAL };    // hertz/material = hertz once k is known
enum Damping { VELOCITY = 0, MASS_VELOCITY = 1, VISCOELASTIC = 2, TSUJI = 3, NDAMPING };
enum Tangential { LINEAR_NOHISTORY = 0, LINEAR_HISTORY = 1, MINDLIN = 2, NTANGENTIAL };
enum Rolling { ROLL_NONE = 0, ROLL_SDS = 1, NROLLING };
enum Twisting { TWIST_NONE = 0, TWIST_MARSHALL = 1, TWIST_SDS = 2, NTWISTING };

// the coefficients of one type pair, as LAMMPS holds them after mixing
struct ContactCoeffs {
  double kn = 0.0;          // normal stiffness k (hertz/material: 4/3 E*)
  double damp = 0.0;        // normal damping coefficient (tsuji: the Tsuji factor)
  double pulloff = 0.0;     // dmt: 4 pi gamma (times R_eff: the pull-off force)
  double kt = 0.0;          // tangential stiffness (mindlin: times a)
  double xt = 0.0;          // tangential damping over normal damping
  double mu = 0.0;          // friction coefficient
  double kroll = 0.0, gamroll = 0.0, muroll = 0.0;       // rolling sds
  double ktwist = 0.0, gamtwist = 0.0, mutwist = 0.0;    // twisting sds
  int limit_damping = 0;    // no attractive normal force from the damping
  int history_index = 0;    // first history value of the tangential model
  int rolling_index = 0;    // ... of the rolling model (LAMMPS's layout)
  int twisting_index = 0;   // ... of the twisting model
};    // doubles, then an even number of ints: no padding (compared with memcmp)

// the geometry and kinematics of a touching pair
struct PairIn {
  const double *dx;                      // x_i - x_j
  double rsq, radi, radj, radsum, meff;
  const double *vi, *vj, *omegai, *omegaj;
};

// forces on i (on j: minus), torques on i and on j
struct PairOut {
  double f[3], ti[3], tj[3];
};

// rotate v into the plane normal to the unit vector n, keeping its length
inline void rotate_rescale(double *v, const double *n)
{
  const double along = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
  const double len0 = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int k = 0; k < 3; k++) v[k] = v[k] - along * n[k];
  const double len1 = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double s = len1 > 0 ? len0 / len1 : 0;
  for (int k = 0; k < 3; k++) v[k] *= s;
}

// the same, not inlined: its address for a per-type-pair table
template <int N, int D, int T, int R, int W>
void contact_call(const ContactCoeffs &c, double dt, bool update, const PairIn &p,
                  double *history, PairOut &out);

// one touching pair (r < R_i + R_j); history: the pair's history values (null without
// tangential history), update: advance the history (false in a run's set-up, as LAMMPS);
// R, W: rolling and twisting models (none: no code)
template <int N, int D, int T, int R, int W>
CAPILLARY_INLINE void contact(const ContactCoeffs &c, double dt, bool update, const PairIn &p,
                    double *history, PairOut &out)
{
  constexpr double EPS_FRAME = 1e-10;    // frame rotation threshold, as LAMMPS's
  const double *dx = p.dx;
  // R_eff = R_i R_j / (R_i + R_j), for the contact radius and the pull-off force only
  constexpr bool need_a =
      (N != HOOKE) || (D == VISCOELASTIC) || (T == MINDLIN) || (W == TWIST_MARSHALL);
  const double reff = (need_a || N == DMT || R != ROLL_NONE) ? p.radi * p.radj / p.radsum : 0.0;
  const double r = std::sqrt(p.rsq);
  const double rinv = 1.0 / r;
  const double delta = p.radsum - r;
  const double dR = delta * reff;

  double vr[3], nx[3];
  for (int k = 0; k < 3; k++) vr[k] = p.vi[k] - p.vj[k];
  for (int k = 0; k < 3; k++) nx[k] = rinv * dx[k];
  const double vnnr = vr[0] * nx[0] + vr[1] * nx[1] + vr[2] * nx[2];
  double vt[3], wr[3], vtr[3];
  for (int k = 0; k < 3; k++) vt[k] = vr[k] - vnnr * nx[k];
  for (int k = 0; k < 3; k++) wr[k] = p.radi * p.omegai[k] + p.radj * p.omegaj[k];
  // relative tangential velocity at the contact: v_t - (R_i w_i + R_j w_j) x n
  vtr[0] = vt[0] - (wr[1] * nx[2] - wr[2] * nx[1]);
  vtr[1] = vt[1] - (wr[2] * nx[0] - wr[0] * nx[2]);
  vtr[2] = vt[2] - (wr[0] * nx[1] - wr[1] * nx[0]);

  const double a = need_a ? std::sqrt(dR) : 0.0;

  double fnormal, fpulloff = 0.0;
  if (N == HOOKE) fnormal = c.kn * delta;
  else fnormal = c.kn * a * delta;
  if (N == DMT) {
    fpulloff = c.pulloff * reff;
    fnormal -= fpulloff;
  }

  double dprefactor;
  if (D == VELOCITY) dprefactor = c.damp;
  else if (D == MASS_VELOCITY) dprefactor = c.damp * p.meff;
  else if (D == VISCOELASTIC) dprefactor = c.damp * p.meff * a;
  else {
    double s = 0.0;
    if (delta > 0.0) {
      s = p.meff * fnormal / delta;
      if (0.0 > s) s = 0.0;
    }
    dprefactor = c.damp * std::sqrt(s);
  }
  double fntot = fnormal + (-dprefactor * vnnr);
  if (c.limit_damping && fntot < 0.0) fntot = 0.0;
  const double fncrit = (N == DMT) ? std::fabs(fnormal + 2.0 * fpulloff) : std::fabs(fntot);

  const double damp_t = c.xt * dprefactor;
  double fs[3];
  if (T == LINEAR_NOHISTORY) {
    const double vrel = std::sqrt(vtr[0] * vtr[0] + vtr[1] * vtr[1] + vtr[2] * vtr[2]);
    const double fscrit = c.mu * fncrit;
    const double fsmag = damp_t * vrel;
    double ft = 0.0;
    if (vrel != 0.0) ft = (fscrit < fsmag ? fscrit : fsmag) / vrel;
    for (int k = 0; k < 3; k++) fs[k] = -ft * vtr[k];
  } else {
    double *h = history + c.history_index;
    const double fscrit = fncrit * c.mu;
    const double k_t = (T == MINDLIN) ? c.kt * a : c.kt;
    if (update) {
      const double along = h[0] * nx[0] + h[1] * nx[1] + h[2] * nx[2];
      if (std::fabs(along) * k_t > EPS_FRAME * fscrit) rotate_rescale(h, nx);
      for (int k = 0; k < 3; k++) h[k] = h[k] + dt * vtr[k];
    }
    double fdamp[3];
    for (int k = 0; k < 3; k++) fs[k] = -k_t * h[k];
    for (int k = 0; k < 3; k++) fdamp[k] = -damp_t * vtr[k];
    for (int k = 0; k < 3; k++) fs[k] = fs[k] + fdamp[k];
    const double magfs = std::sqrt(fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2]);
    if (magfs > fscrit) {
      const double shrmag = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      if (shrmag != 0.0) {
        // Coulomb cap: the spring stretched back to what the capped force needs
        const double s = fscrit / magfs;
        for (int k = 0; k < 3; k++) fs[k] *= s;
        const double back = -1.0 / k_t;
        for (int k = 0; k < 3; k++) h[k] = (fs[k] - fdamp[k]) * back;
      } else {
        fs[0] = fs[1] = fs[2] = 0.0;
      }
    }
  }

  for (int k = 0; k < 3; k++) out.f[k] = fntot * nx[k] + fs[k];
  // torque -(n x F_t), times the distance to the contact point of each sphere
  double t[3];
  t[0] = -(nx[1] * fs[2] - nx[2] * fs[1]);
  t[1] = -(nx[2] * fs[0] - nx[0] * fs[2]);
  t[2] = -(nx[0] * fs[1] - nx[1] * fs[0]);
  const double li = p.radi - 0.5 * delta;
  const double lj = p.radj - 0.5 * delta;
  for (int k = 0; k < 3; k++) {
    out.ti[k] = t[k] * li;
    out.tj[k] = t[k] * lj;
  }

  if constexpr (R != ROLL_NONE || W != TWIST_NONE) {
    double relrot[3];    // w_i - w_j
    for (int k = 0; k < 3; k++) relrot[k] = p.omegai[k] - p.omegaj[k];
    if constexpr (R == ROLL_SDS) {
      double vrl[3], hr[3], fr[3];
      vrl[0] = reff * (relrot[1] * nx[2] - relrot[2] * nx[1]);
      vrl[1] = reff * (relrot[2] * nx[0] - relrot[0] * nx[2]);
      vrl[2] = reff * (relrot[0] * nx[1] - relrot[1] * nx[0]);
      double *hroll = history + c.rolling_index;
      for (int k = 0; k < 3; k++) hr[k] = hroll[k];
      const double frcrit = c.muroll * fncrit;
      if (update) {
        const double along = hr[0] * nx[0] + hr[1] * nx[1] + hr[2] * nx[2];
        if (std::fabs(along) * c.kroll > EPS_FRAME * frcrit) rotate_rescale(hr, nx);
        for (int k = 0; k < 3; k++) hr[k] = hr[k] + dt * vrl[k];
      }
      for (int k = 0; k < 3; k++) fr[k] = -c.kroll * hr[k] + -c.gamroll * vrl[k];
      const double magfr = std::sqrt(fr[0] * fr[0] + fr[1] * fr[1] + fr[2] * fr[2]);
      if (magfr > frcrit) {
        const double rollmag = std::sqrt(hr[0] * hr[0] + hr[1] * hr[1] + hr[2] * hr[2]);
        if (rollmag != 0.0) {
          // Coulomb cap: the rolling spring stretched back to the capped resistance
          const double kinv = 1.0 / c.kroll;
          const double finv = 1.0 / magfr;
          const double sh = -frcrit * kinv * finv;
          const double sv = -c.gamroll * kinv;
          for (int k = 0; k < 3; k++) hr[k] = sh * fr[k] + sv * vrl[k];
          const double sf = frcrit * finv;
          for (int k = 0; k < 3; k++) fr[k] *= sf;
        } else {
          fr[0] = fr[1] = fr[2] = 0.0;
        }
      }
      // the history is kept only when it advances (not in a run's set-up)
      if (update)
        for (int k = 0; k < 3; k++) hroll[k] = hr[k];
      double tr[3];    // R_eff n x F_roll
      tr[0] = reff * (nx[1] * fr[2] - nx[2] * fr[1]);
      tr[1] = reff * (nx[2] * fr[0] - nx[0] * fr[2]);
      tr[2] = reff * (nx[0] * fr[1] - nx[1] * fr[0]);
      for (int k = 0; k < 3; k++) {
        out.ti[k] = out.ti[k] + tr[k];
        out.tj[k] = out.tj[k] - tr[k];
      }
    }
    if constexpr (W != TWIST_NONE) {
      const double magtwist = relrot[0] * nx[0] + relrot[1] * nx[1] + relrot[2] * nx[2];
      double kw, gw, muw;
      if constexpr (W == TWIST_MARSHALL) {
        // Marshall (2009) eq. 32: from the tangential spring, damper and friction
        constexpr double TWOTHIRDS = 2.0 / 3.0;
        kw = 0.5 * c.kt * a * a;
        gw = 0.5 * damp_t * a * a;
        muw = TWOTHIRDS * c.mu * a;
      } else {
        kw = c.ktwist;
        gw = c.gamtwist;
        muw = c.mutwist;
      }
      double *ht = history + c.twisting_index;
      if (update) ht[0] += magtwist * dt;
      double mt = -kw * ht[0] - gw * magtwist;
      const double sign = (double) ((magtwist > 0) - (magtwist < 0));
      const double mtcrit = muw * fncrit;
      if (std::fabs(mt) > mtcrit) {
        ht[0] = (mtcrit * sign - gw * magtwist) / kw;
        mt = -mtcrit * sign;
      }
      for (int k = 0; k < 3; k++) {
        const double tw = mt * nx[k];
        out.ti[k] = out.ti[k] + tw;
        out.tj[k] = out.tj[k] - tw;
      }
    }
  }
}

template <int N, int D, int T, int R, int W>
void contact_call(const ContactCoeffs &c, double dt, bool update, const PairIn &p,
                  double *history, PairOut &out)
{
  contact<N, D, T, R, W>(c, dt, update, p, history, out);
}

}    // namespace Contact
}    // namespace Capillary

#endif
