// Force error of each capillary law against the Young-Laplace reference, and
// its cost per evaluation, measured side by side in one run.
//
//   build/laws_error_cost [nsteps]     (built with the plugin: bash tools/lammps/build.sh)
//
// Grid (theta = 0): size ratio r in {1, 1.5, 2, 3, 5, 10}; bridge volume
// V = f (4/3) pi R_small^3, f in {1e-4, 1e-3, 1e-2, 1e-1}; 21 gaps in
// [0, d_rupt], d_rupt = V^(1/3) (Lian).  R_small = 1, gamma = 1.  Reference:
// the Young-Laplace solution continued in gap (RK4, nsteps steps, default 400);
// points beyond its largest stable gap are counted, not compared.
// Cost: ns per call over 2^20 random bridges of the grid's ranges, median of 5
// interleaved repetitions, ratio to richefeu.
#include "capillary_law.h"
#include "capillary_models.h"
#include "capillary_yl_table.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using namespace Capillary;
namespace YL = Capillary::YoungLaplace;

namespace {
const double RS[] = {1.0, 1.5, 2.0, 3.0, 5.0, 10.0};
const double FV[] = {1e-4, 1e-3, 1e-2, 1e-1};
const int NGAP = 21;
const double TH = 0.0, G = 1.0;

struct Stat {
  double emax = 0.0, esum2 = 0.0;
  int n = 0;
  void add(double e)
  {
    emax = std::max(emax, e);
    esum2 += e * e;
    n++;
  }
  double rms() const { return n ? std::sqrt(esum2 / n) : 0.0; }
};

double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}    // namespace

int main(int argc, char **argv)
{
  YL::Options opt;
  opt.nsteps = argc > 1 ? atoi(argv[1]) : 400;
  const double kap = kappa(G, TH);

  // the table the pair style would build for these ranges (same node spacing)
  double vmin = HUGE_VAL, vmax = 0.0;
  for (double r : RS)
    for (double f : FV) {
      const double rh = harmonic_radius(1.0, r), v = f * 4.0 / 3.0 * PI / (rh * rh * rh);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
  vmin /= 1.02;
  vmax *= 1.02;
  const double rmax = 10.0 * 1.02;
  const int nq = (int) std::ceil(std::log(vmax / vmin) / 0.25) + 1;
  const int nr = (int) std::ceil(std::log(rmax) / 0.15) + 1;
  YL::Options topt;
  topt.nsteps = 200;
  double t0 = now();
  YL::Table table;
  const int bad = table.build(TH, vmin, vmax, rmax, nq, nr, 33, topt);
  const double tbuild = now() - t0;
  printf("young-laplace table: %d x %d x 33 nodes, %.1f kB, built in %.2f s (%d failed nodes)\n",
         nq, nr, table.bytes() / 1024.0, tbuild, bad);

  const char *names[4] = {"richefeu", "willett", "rabinovich", "young-laplace table"};
  Stat all[4];
  Stat per_r[4][6];
  int nref = 0, nnosol = 0;
  t0 = now();
  for (int ir = 0; ir < 6; ir++)
    for (double f : FV) {
      const double r1 = 1.0, r2 = RS[ir], V = f * 4.0 / 3.0 * PI;
      const double L = harmonic_radius(r1, r2), dr = rupture_distance(V, TH);
      YL::Branch br(r1 / L, r2 / L, TH, V / (L * L * L), opt);
      bool alive = br.ok();
      for (int k = 0; k < NGAP; k++) {
        const double gap = dr * k / (NGAP - 1);
        if (alive && k > 0) alive = br.advance(gap / L, 1e-6);
        if (!alive) {
          nnosol++;
          continue;
        }
        nref++;
        const double ref = G * L * br.current().force;
        double fl[4];
        fl[0] = capillary_force(gap, kap, geometric_radius(r1, r2), decay_length(V, r1, r2, 0.9));
        fl[1] = willett_force(gap, kap, L, V);
        fl[2] = rabinovich_force(gap, G, TH, L, V);
        if (table.force(gap, r1, r2, V, G, fl[3])) fl[3] = NAN;
        for (int m = 0; m < 4; m++) {
          const double e = std::fabs(fl[m] - ref) / ref;
          all[m].add(e);
          per_r[m][ir].add(e);
        }
      }
    }
  const double tref = now() - t0;
  printf("reference: %d points solved, %d beyond the largest stable gap, %.2f s\n\n", nref,
         nnosol, tref);

  // cost: random bridges in the grid's ranges
  const int N = 1 << 20;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> gap(N), ra(N), rb(N), vb(N);
  for (int k = 0; k < N; k++) {
    ra[k] = 1.0;
    rb[k] = std::exp(U(rng) * std::log(10.0));
    vb[k] = std::exp(std::log(1e-4) + U(rng) * std::log(1e3)) * 4.0 / 3.0 * PI;
    gap[k] = U(rng) * rupture_distance(vb[k], TH);
  }
  double ns[4][5];
  volatile double sink = 0.0;
  for (int rep = 0; rep < 5; rep++)
    for (int m = 0; m < 4; m++) {
      double acc = 0.0;
      const double a = now();
      switch (m) {
        case 0:
          for (int k = 0; k < N; k++)
            acc += capillary_force(gap[k], kap, geometric_radius(ra[k], rb[k]),
                                   decay_length(vb[k], ra[k], rb[k], 0.9));
          break;
        case 1:
          for (int k = 0; k < N; k++)
            acc += willett_force(gap[k], kap, harmonic_radius(ra[k], rb[k]), vb[k]);
          break;
        case 2:
          for (int k = 0; k < N; k++)
            acc += rabinovich_force(gap[k], G, TH, harmonic_radius(ra[k], rb[k]), vb[k]);
          break;
        default:
          for (int k = 0; k < N; k++) {
            double f;
            table.force(gap[k], ra[k], rb[k], vb[k], G, f);
            acc += f;
          }
      }
      ns[m][rep] = (now() - a) / N * 1e9;
      sink = sink + acc;
    }
  double med[4];
  for (int m = 0; m < 4; m++) {
    std::sort(ns[m], ns[m] + 5);
    med[m] = ns[m][2];
  }
  // a direct solve: continuation from contact, as the reference does per point
  const int NS = 20;
  t0 = now();
  for (int k = 0; k < NS; k++) {
    const YL::Result r = YL::solve(1.0, rb[k], 0.5 * gap[k], vb[k], TH, G, opt);
    sink = sink + r.force;
  }
  const double tdirect = (now() - t0) / NS * 1e9;

  printf("| law | max rel. error | RMS rel. error | ns / evaluation | cost / richefeu |\n");
  printf("|---|---|---|---|---|\n");
  for (int m = 0; m < 4; m++)
    printf("| %s | %.3g | %.3g | %.1f | %.2f |\n", names[m], all[m].emax, all[m].rms(), med[m],
           med[m] / med[0]);
  printf("| young-laplace direct solve (nsteps %d) | reference | | %.3g | %.3g |\n\n", opt.nsteps,
         tdirect, tdirect / med[0]);
  printf("max rel. error by size ratio:\n| law |");
  for (double r : RS) printf(" r=%g |", r);
  printf("\n|---|---|---|---|---|---|---|\n");
  for (int m = 0; m < 4; m++) {
    printf("| %s |", names[m]);
    for (int ir = 0; ir < 6; ir++) printf(" %.3g |", per_r[m][ir].emax);
    printf("\n");
  }
  return 0;
}
