// Print the capillary force of one law at given gaps from the pure functions
// of src/PAIR_CAPILLARY (no LAMMPS): the reference of tests/decks/test_laws.py.
//
//   capillary_law_values MODEL gamma_s theta_deg V R1 R2 gap [gap ...]
//
// MODEL: richefeu (decay prefactor 0.9), willett, rabinovich, young-laplace
// (a direct solve, not the table).  One line per gap: "gap force ok",
// force >= 0 attractive, ok = 0 when young-laplace has no solution.
#include "capillary_law.h"
#include "capillary_models.h"
#include "capillary_young_laplace.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace Capillary;

int main(int argc, char **argv)
{
  if (argc < 8) {
    fprintf(stderr, "usage: %s MODEL gamma_s theta_deg V R1 R2 gap [gap ...]\n", argv[0]);
    return 2;
  }
  const char *model = argv[1];
  const double g = atof(argv[2]), th = atof(argv[3]) * PI / 180.0, v = atof(argv[4]);
  const double r1 = atof(argv[5]), r2 = atof(argv[6]);
  const double kap = kappa(g, th), rh = harmonic_radius(r1, r2), rg = geometric_radius(r1, r2);
  for (int k = 7; k < argc; k++) {
    const double gap = atof(argv[k]);
    double f = 0.0;
    int ok = 1;
    if (!strcmp(model, "richefeu"))
      f = capillary_force(gap, kap, rg, decay_length(v, r1, r2, 0.9));
    else if (!strcmp(model, "willett"))
      f = willett_force(gap, kap, rh, v);
    else if (!strcmp(model, "rabinovich"))
      f = rabinovich_force(gap, g, th, rh, v);
    else if (!strcmp(model, "young-laplace")) {
      const YoungLaplace::Result r = YoungLaplace::solve(r1, r2, gap, v, th, g);
      f = r.force;
      ok = r.ok;
    } else {
      fprintf(stderr, "unknown model %s\n", model);
      return 2;
    }
    printf("%.17g %.17g %d\n", gap, f, ok);
  }
  return 0;
}
