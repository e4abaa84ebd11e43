/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   The bridge force kernel: the constants of one bridge, computed once when
   the bridge (or the engine's list of bridges) is made, and the force from
   them at every step.  These are the formulas of capillary_law.h with the
   per-bridge factors taken out of the loop; tests/unit/test_capillary_kernel.cpp
   checks them against those formulas.  Pure C++, no LAMMPS types.
------------------------------------------------------------------------- */

#ifndef CAPILLARY_KERNEL_H
#define CAPILLARY_KERNEL_H

#include "capillary_coeffs.h"
#include "capillary_law.h"

#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// four lanes (AVX2) where the compiler can build a function for it and the processor
// has it (chosen at run time: the plugin is built for any x86-64); without FMA, so that
// every lane does the scalar operations, one rounding each
#if defined(__x86_64__) && defined(__GNUC__) && !defined(CAPILLARY_NO_SIMD) && \
    !defined(CAPILLARY_NO_AVX2)
#define CAPILLARY_AVX2 1
#include <immintrin.h>
#define CAPILLARY_TARGET_AVX2 __attribute__((target("avx2")))
#endif

namespace Capillary {

struct BridgeConstants {
  double radsum;    // R_i + R_j
  double cutsq;     // (R_i + R_j + d_rupt)^2: beyond it the bridge ruptures (Lian et al.)
  double kr;        // kappa sqrt(R_i R_j): the force at contact (Richefeu et al. eq. 1)
  double invlam;    // 1 / lambda, lambda = c h(r) sqrt(V / R')  (Richefeu et al. eq. 3)
  double lubc;      // 3/2 pi eta R_i R_j: the Reynolds coefficient times the film thickness
  double delta0;    // asperity length (the film thickness at and inside contact)
  double cmax1;     // m_eff / dt: the lubrication bound with one bridge per atom
};

// the constants of a bridge of volume vb between spheres of radii ri, rj and masses mi, mj
inline BridgeConstants bridge_constants(const LiquidCoeff &c, double vb, double ri, double rj,
                                        double mi, double mj, double dt)
{
  BridgeConstants b;
  b.radsum = ri + rj;
  const double reach = b.radsum + rupture_distance(vb, c.theta);
  b.cutsq = reach * reach;
  b.kr = c.kappa * geometric_radius(ri, rj);
  b.invlam = 1.0 / decay_length(vb, ri, rj, c.cdecay);
  b.lubc = c.lub ? 1.5 * PI * ri * rj * c.eta : 0.0;
  b.delta0 = c.delta0;
  const double meff = mi * mj / (mi + mj);
  b.cmax1 = lubrication_bound(meff, dt, 1);
  return b;
}

// the bridge has ruptured: its gap exceeds d_rupt (rsq = squared centre distance)
inline bool bridge_ruptured(double rsq, const BridgeConstants &b) { return rsq > b.cutsq; }

// exp(-y) for y >= 0, inlined for the force loop (a libm call per bridge was a tenth of
// a wet step).  Table method (Tang, ACM TOMS 15, 144, 1989): y = (k + j/N) ln2 + r with
// N = 256, |r| <= ln2 / 2N; exp(-y) = 2^-k 2^(-j/N) exp(-r), exp(-r) by its Taylor
// series to r^4 (truncation below 4e-17), 2^-k from the exponent bits.  Within a few
// ulp of std::exp (tests/unit/test_capillary_kernel.cpp).
struct ExpTable {
  static constexpr int N = 256;
  double t[N];    // 2^(-j/N)
  ExpTable()
  {
    for (int j = 0; j < N; j++) t[j] = std::exp2(-(double) j / N);
  }
};

inline const ExpTable exp_table;    // one per program (C++17 inline variable)

constexpr double N_OVER_LN2 = 369.329930467574818;         // 256 / ln2
constexpr double LN2_OVER_N_HI = 2.70760617331689e-03;    // ln2 / 256 to 32 bits: m * HI is exact
constexpr double LN2_OVER_N_LO = 7.453964567463233e-13;   // the rest of ln2 / 256

// the table method for 0 <= y < 700 (no test of the range: the force pass calls it on
// a block of bridges without a branch, and takes the others apart)
inline double exp_neg_core(double y)
{
  const ExpTable &table = exp_table;
  // round to nearest by truncation (y >= 0): one SSE2 conversion, no libm call; m <
  // 700 N / ln2 + 1 < 2^18 fits an int, whose packed conversion SSE2 has
  const int m = (int) (y * N_OVER_LN2 + 0.5);
  const double mf = (double) m;
  const double r = (y - mf * LN2_OVER_N_HI) - mf * LN2_OVER_N_LO;
  const double r2 = r * r;
  // exp(-r) = (1 - r) + r^2 ((1/2 - r/6) + r^2/24), two short chains (Estrin)
  const double p = (1.0 - r) + r2 * ((0.5 - r * (1.0 / 6.0)) + r2 * (1.0 / 24.0));
  const int k = m >> 8;
  const unsigned long long bits = (unsigned long long) (1023 - k) << 52;
  double two;
  std::memcpy(&two, &bits, sizeof(two));
  return (table.t[m & 255] * p) * two;
}

#if defined(__SSE2__)
// exp_neg_core of two values at once (SSE2, which every x86-64 has): the same operations
// in the same order on each lane, so the same bits as exp_neg_core lane by lane
// (tests/unit/test_capillary_kernel.cpp); only the table is read lane by lane
inline __m128d exp_neg_core2(__m128d y)
{
  const ExpTable &table = exp_table;
  const __m128d mf_in = _mm_add_pd(_mm_mul_pd(y, _mm_set1_pd(N_OVER_LN2)), _mm_set1_pd(0.5));
  const __m128i m = _mm_cvttpd_epi32(mf_in);    // two ints in the low half
  const __m128d mf = _mm_cvtepi32_pd(m);
  const __m128d r = _mm_sub_pd(_mm_sub_pd(y, _mm_mul_pd(mf, _mm_set1_pd(LN2_OVER_N_HI))),
                               _mm_mul_pd(mf, _mm_set1_pd(LN2_OVER_N_LO)));
  const __m128d r2 = _mm_mul_pd(r, r);
  const __m128d inner = _mm_add_pd(_mm_sub_pd(_mm_set1_pd(0.5), _mm_mul_pd(r, _mm_set1_pd(1.0 / 6.0))),
                                   _mm_mul_pd(r2, _mm_set1_pd(1.0 / 24.0)));
  const __m128d p = _mm_add_pd(_mm_sub_pd(_mm_set1_pd(1.0), r), _mm_mul_pd(r2, inner));
  // 2^-k: the exponent field 1023 - k (> 0) of each lane, widened to 64 bits and shifted
  const __m128i e = _mm_sub_epi32(_mm_set1_epi32(1023), _mm_srai_epi32(m, 8));
  const __m128d two = _mm_castsi128_pd(_mm_slli_epi64(_mm_unpacklo_epi32(e, _mm_setzero_si128()), 52));
  const __m128i idx = _mm_and_si128(m, _mm_set1_epi32(255));
  const __m128d t = _mm_set_pd(table.t[_mm_cvtsi128_si32(_mm_shuffle_epi32(idx, 1))],
                               table.t[_mm_cvtsi128_si32(idx)]);
  return _mm_mul_pd(_mm_mul_pd(t, p), two);
}
#endif

#if defined(CAPILLARY_AVX2)
// exp_neg_core of four values at once (AVX2): the operations of exp_neg_core2 on four
// lanes, so the same bits as exp_neg_core lane by lane (tests/unit/test_capillary_kernel.cpp)
CAPILLARY_TARGET_AVX2 inline __m256d exp_neg_core4(__m256d y)
{
  const ExpTable &table = exp_table;
  const __m256d mf_in =
      _mm256_add_pd(_mm256_mul_pd(y, _mm256_set1_pd(N_OVER_LN2)), _mm256_set1_pd(0.5));
  const __m128i m = _mm256_cvttpd_epi32(mf_in);    // four ints
  const __m256d mf = _mm256_cvtepi32_pd(m);
  const __m256d r =
      _mm256_sub_pd(_mm256_sub_pd(y, _mm256_mul_pd(mf, _mm256_set1_pd(LN2_OVER_N_HI))),
                    _mm256_mul_pd(mf, _mm256_set1_pd(LN2_OVER_N_LO)));
  const __m256d r2 = _mm256_mul_pd(r, r);
  const __m256d inner =
      _mm256_add_pd(_mm256_sub_pd(_mm256_set1_pd(0.5), _mm256_mul_pd(r, _mm256_set1_pd(1.0 / 6.0))),
                    _mm256_mul_pd(r2, _mm256_set1_pd(1.0 / 24.0)));
  const __m256d p = _mm256_add_pd(_mm256_sub_pd(_mm256_set1_pd(1.0), r), _mm256_mul_pd(r2, inner));
  // 2^-k: the exponent field 1023 - k of each lane, widened to 64 bits and shifted
  const __m128i e = _mm_sub_epi32(_mm_set1_epi32(1023), _mm_srai_epi32(m, 8));
  const __m256d two = _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_cvtepi32_epi64(e), 52));
  const __m128i idx = _mm_and_si128(m, _mm_set1_epi32(255));
  alignas(16) int ix[4];
  _mm_store_si128(reinterpret_cast<__m128i *>(ix), idx);
  const __m256d t = _mm256_set_pd(table.t[ix[3]], table.t[ix[2]], table.t[ix[1]], table.t[ix[0]]);
  return _mm256_mul_pd(_mm256_mul_pd(t, p), two);
}
#endif

inline double exp_neg(double y)
{
  if (!(y < 700.0)) return std::exp(-y);    // far tail, NaN
  return exp_neg_core(y);
}

// Richefeu et al. (2006) eq. 1 from the cached constants: kappa R under overlap,
// kappa R exp(-gap / lambda) in the gap
inline double richefeu_cached(double gap, const BridgeConstants &b)
{
  return gap <= 0.0 ? b.kr : b.kr * exp_neg(gap * b.invlam);
}

// Reynolds' lubrication force with the asperity cut-off and CAPILLARY's bound
// (capillary_law.h lubrication_coeff, lubrication_bound); z = the larger bridge
// count of the two atoms, vn > 0 when the gap closes (the force is then repulsive)
inline double lubrication_cached(double gap, double vn, int z, const BridgeConstants &b)
{
  const double c = b.lubc / ((gap > 0.0 ? gap : 0.0) + b.delta0);
  const double cmax = z > 1 ? b.cmax1 / z : b.cmax1;
  return (c < cmax ? c : cmax) * vn;
}

}    // namespace Capillary

#endif
