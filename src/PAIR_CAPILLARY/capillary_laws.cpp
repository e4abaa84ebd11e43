/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   Bridge engine, unit "laws" -- see capillary_laws.h
------------------------------------------------------------------------- */

#include "capillary_laws.h"

#include "capillary_input.h"
#include "capillary_law.h"
#include "capillary_models.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "update.h"
#include "utils.h"

#include <cmath>

using namespace LAMMPS_NS;
using Capillary::LiquidCoeff;

/* ---------------------------------------------------------------------- */

BridgeLaws::BridgeLaws(LAMMPS *lmp, const LiquidInput &in) : Pointers(lmp), input(in), has_yl(0) {}

/* ----------------------------------------------------------------------
   young-laplace type pairs: a table over V/R'^3, size ratio and gap for the
   radii of the pair's types present now (per-type extremes, all ranks) and
   the pair's own (mixed) V_b and theta.  A table that covers the ranges is
   kept (or shared with another type pair); otherwise one is built.
------------------------------------------------------------------------- */

void BridgeLaws::update_tables()
{
  const int nt = input.ntypes();
  if (table_of.size() != (size_t) (nt + 1) * (nt + 1))
    table_of.assign((size_t) (nt + 1) * (nt + 1), nullptr);
  has_yl = 0;
  for (int i = 1; i <= nt; i++)
    for (int j = i; j <= nt; j++)
      has_yl |= input.lc(i, j).cap && input.lc(i, j).model == Capillary::YOUNG_LAPLACE;
  if (!has_yl) return;
  std::vector<double> rmin(nt + 1, HUGE_VAL), rmax(nt + 1, 0.0);
  for (int k = 0; k < atom->nlocal; k++) {
    const int t = atom->type[k];
    rmin[t] = MIN(rmin[t], atom->radius[k]);
    rmax[t] = MAX(rmax[t], atom->radius[k]);
  }
  MPI_Allreduce(MPI_IN_PLACE, rmin.data(), nt + 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(MPI_IN_PLACE, rmax.data(), nt + 1, MPI_DOUBLE, MPI_MAX, world);
  const double margin = 1.02;    // so that round-off at the range ends stays inside
  for (int i = 1; i <= nt; i++)
    for (int j = i; j <= nt; j++) {
      const LiquidCoeff &c = input.lc(i, j);
      if (!c.cap || c.model != Capillary::YOUNG_LAPLACE) continue;
      // no atoms of a type yet: its table is built when they arrive
      if (!(rmax[i] > 0.0) || !(rmax[j] > 0.0)) continue;
      const double hlo = Capillary::harmonic_radius(rmin[i], rmin[j]);
      const double hhi = Capillary::harmonic_radius(rmax[i], rmax[j]);
      double vmin = c.vbridge / (hhi * hhi * hhi), vmax = c.vbridge / (hlo * hlo * hlo);
      double rat = MAX(rmax[i] / rmin[j], rmax[j] / rmin[i]);
      if (i == j && rmin[i] == rmax[i]) rat = 1.0;
      if (vmax > vmin * (1.0 + 1e-12)) {
        vmin /= margin;
        vmax *= margin;
      } else {
        vmax = vmin;
      }
      if (rat > 1.0 + 1e-12) rat *= margin;
      else rat = 1.0;
      auto covers = [&](const Table &e) {
        return e.theta == c.theta && e.vmin <= vmin && e.vmax >= vmax && e.rmax >= rat &&
            (e.vmax > e.vmin) == (vmax > vmin) && (e.rmax > 1.0) == (rat > 1.0);
      };
      std::shared_ptr<Table> &mine = table_of[i * (nt + 1) + j];
      if (mine && covers(*mine)) continue;
      mine = nullptr;
      for (const auto &e : tables)
        if (covers(*e)) mine = e;
      if (!mine) {
        // nodes: 0.25 in ln(V/R'^3), 0.15 in ln(r), 33 gaps
        const int nq = vmax > vmin ? MAX(4, (int) ceil(log(vmax / vmin) / 0.25) + 1) : 1;
        const int nr = rat > 1.0 ? MAX(4, (int) ceil(log(rat) / 0.15) + 1) : 1;
        const int nx = 33;
        Capillary::YoungLaplace::Options opt;
        opt.nsteps = 200;
        auto e = std::make_shared<Table>();
        e->theta = c.theta;
        e->vmin = vmin;
        e->vmax = vmax;
        e->rmax = rat;
        const double t0 = MPI_Wtime();
        const int bad = e->table.build(c.theta, vmin, vmax, rat, nq, nr, nx, opt);
        if (bad)
          error->all(FLERR, "pair {}: no Young-Laplace bridge at contact for {} table node(s) "
                     "of types {} {} (V/R'^3 in [{:.6g}, {:.6g}], size ratio up to {:.6g})",
                     input.style(), bad, i, j, vmin, vmax, rat);
        if (comm->me == 0)
          utils::logmesg(lmp, "pair {}: young-laplace table for types {} {}: V/R'^3 in "
                         "[{:.6g}, {:.6g}] ({} nodes), size ratio in [1, {:.6g}] ({} nodes), "
                         "{} gaps; smallest stable-gap end {:.4g} d_rupt; {:.3g} s\n",
                         input.style(), i, j, vmin, vmax, nq, rat, nr, nx, e->table.xtop_min(),
                         MPI_Wtime() - t0);
        tables.push_back(e);
        mine = e;
      }
    }
  for (int i = 1; i <= nt; i++)
    for (int j = 1; j < i; j++) table_of[i * (nt + 1) + j] = table_of[j * (nt + 1) + i];
}

/* ----------------------------------------------------------------------
   the capillary force magnitude of a non-default law (>= 0, attractive)
------------------------------------------------------------------------- */

double BridgeLaws::closed_form(int model, double gap, int i, int j, double vb, tagint jtag) const
{
  const double *radius = atom->radius;
  const int ti = atom->type[i], tj = atom->type[j];
  const LiquidCoeff &c = input.lc(ti, tj);
  switch (model) {
    case Capillary::RICHEFEU:    // the links use the cached form of the same law
    {
      const double lambda = Capillary::decay_length(vb, radius[i], radius[j], c.cdecay);
      return Capillary::capillary_force(gap, c.kappa,
                                        Capillary::geometric_radius(radius[i], radius[j]), lambda);
    }
    case Capillary::WILLETT:
      return Capillary::willett_force(gap, c.kappa,
                                      Capillary::harmonic_radius(radius[i], radius[j]), vb);
    case Capillary::RABINOVICH:
      return Capillary::rabinovich_force(gap, c.gamma_s, c.theta,
                                         Capillary::harmonic_radius(radius[i], radius[j]), vb);
    default: {
      const Table *e = table_of.empty() ? nullptr : table_of[ti * (input.ntypes() + 1) + tj].get();
      double fc = 0.0;
      if (!e || e->table.force(gap, radius[i], radius[j], vb, c.gamma_s, fc))
        error->one(FLERR, "pair {}: bridge {}-{} (radii {:.8g} {:.8g}, volume {:.8g}) lies "
                   "outside the young-laplace table of types {} {}; its radii or volume were "
                   "not present at the last re-neighbouring", input.style(), atom->tag[i], jtag,
                   radius[i], radius[j], vb, ti, tj);
      return fc;
    }
  }
}

/* ----------------------------------------------------------------------
   WARNING if the time step exceeds the critical step of the stiffest
   contact spring-dashpot or lubrication dashpot on the lightest pair
------------------------------------------------------------------------- */

void BridgeLaws::stability_warning(const std::function<double(int, int, double)> &contact_step)
{
  double mmin = HUGE_VAL, rmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    mmin = MIN(mmin, atom->rmass[i]);
    rmax = MAX(rmax, atom->radius[i]);
  }
  MPI_Allreduce(MPI_IN_PLACE, &mmin, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(MPI_IN_PLACE, &rmax, 1, MPI_DOUBLE, MPI_MAX, world);
  if (!std::isfinite(mmin) || mmin <= 0.0) return;
  const double meff = 0.5 * mmin;
  double dtc = HUGE_VAL, dtl = HUGE_VAL;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      dtc = MIN(dtc, contact_step(i, j, meff));
      const LiquidCoeff &c = input.lc(i, j);
      if (c.lub) {
        const double cl = Capillary::lubrication_coeff(0.0, c.eta, rmax, c.delta0);
        dtl = MIN(dtl, Capillary::critical_step_dashpot(cl, meff));
      }
    }
  if (comm->me == 0) {
    if (update->dt > dtc)
      error->warning(FLERR, "pair {}: timestep {:.6g} exceeds the critical step {:.6g} of the "
                     "contact spring-dashpot (lightest pair)", input.style(), update->dt, dtc);
    if (update->dt > dtl)
      error->warning(FLERR, "pair {}: timestep {:.6g} exceeds the critical step {:.6g} of the "
                     "lubrication dashpot at the asperity cut-off; the lubrication force is "
                     "bounded there (m_eff / (Z dt)), which keeps it stable but weaker than "
                     "Reynolds' law at the smallest gaps", input.style(), update->dt, dtl);
  }
}
