/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   What fix wall/gran/capillary and fix wall/gran/region/capillary share:
   CapillaryWallGran<Parent> is LAMMPS's Parent (FixWallGran or
   FixWallGranRegion, inherited as it is) plus the wall bridges
   (capillary_wall_bridges.h): the liquid words split off before Parent sees
   its arguments (WallLiquidArgs), the global vector and local array, and the
   per-atom data of the bridges chained after Parent's in the arrays, the
   exchange and the per-atom restart, and the step of the bridges (which atoms,
   in which order).  A style's class derives from it and adds only what
   differs: its wall's geometry (wall_of_step(), wall_point()), a check of its
   wall in init(), its global restart.  Without liquid words every
   callback is Parent's own (the fix is Parent, bit for bit).
   Cost: a step O(owned atoms of the group), one virtual call per atom the
   bridges want (no loop when no atom of the rank was wet or bridged at the
   last re-neighbouring); the callbacks add O(1) per atom to Parent's
   (WallBridges::NEXCHANGE doubles in an exchange, NRESTART in a restart
   file); nothing when dry.
------------------------------------------------------------------------- */

#ifndef LMP_CAPILLARY_WALL_GRAN_H
#define LMP_CAPILLARY_WALL_GRAN_H

#include "capillary_wall_bridges.h"

#include "atom.h"

namespace LAMMPS_NS {

template <class Parent>
class CapillaryWallGran : private WallLiquidArgs, public Parent, public CapillaryWallFix {
 public:
  void init() override
  {
    Parent::init();
    // checked here, not in the constructor: an ERROR thrown there after the parent's
    // constructor unwinds through the parent's destructor (see WallLiquidArgs)
    check_wall();
    wb->init();
  }

  // the parent's contacts (the region's also moves a dynamic region to this step), then
  // the bridges; the parent's post_force_respa calls post_force at the outermost level
  void post_force(int vflag) override
  {
    Parent::post_force(vflag);
    if (wb->wet()) bridges();
  }

  double compute_vector(int n) override { return wb->compute_vector(n); }

  double memory_usage() override
  {
    return Parent::memory_usage() + (wb ? wb->memory_usage() : 0.0);
  }

  // ---- per-atom arrays and exchange: the parent's, then the wall bridge record ----
  // (the parent's constructor grows its arrays before wb exists)
  void grow_arrays(int nmax) override
  {
    Parent::grow_arrays(nmax);
    if (wb && wb->wet()) wb->grow(nmax);
  }

  void copy_arrays(int i, int j, int delflag) override
  {
    Parent::copy_arrays(i, j, delflag);
    if (wb->wet()) wb->copy(i, j);
  }

  void set_arrays(int i) override
  {
    Parent::set_arrays(i);
    if (wb->wet()) wb->set(i);
  }

  int pack_exchange(int i, double *buf) override
  {
    int n = Parent::pack_exchange(i, buf);
    if (wb->wet()) n += wb->pack_exchange(i, buf + n);
    return n;
  }

  int unpack_exchange(int nlocal, double *buf) override
  {
    int n = Parent::unpack_exchange(nlocal, buf);
    if (wb->wet()) n += wb->unpack_exchange(nlocal, buf + n);
    return n;
  }

  // ---- per-atom restart: the parent's set (its count first; no set at all without
  // history), the wall bridge record appended as its last values and counted in the
  // first.  Both parents write [count][history...] or nothing, so the plane fix's
  // layout ([count][history_one, if any][record]) is this one ----
  int pack_restart(int i, double *buf) override
  {
    int n = Parent::pack_restart(i, buf);
    if (!wb->wet()) return n;
    if (n == 0) n = 1;
    n += wb->pack_restart(i, buf + n);
    buf[0] = n;
    return n;
  }

  void unpack_restart(int nlocal, int nth) override
  {
    Parent::unpack_restart(nlocal, nth);
    if (!wb->wet()) return;
    double **extra = this->atom->extra;
    int m = 0;
    for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
    const int count = static_cast<int>(extra[nlocal][m]);
    wb->unpack_restart(nlocal, &extra[nlocal][m + count - WallBridges::NRESTART]);
  }

  int size_restart(int nlocal) override { return with_record(Parent::size_restart(nlocal)); }
  int maxsize_restart() override { return with_record(Parent::maxsize_restart()); }

  WallBridges *wall_bridges() override { return wb; }

 protected:
  // the liquid words are split off arg before the parent is built from the rest
  CapillaryWallGran(LAMMPS *lmp, int narg, char **arg) :
      WallLiquidArgs(lmp, narg, arg), Parent(lmp, nlammps(), lammps_argv()), wb(wall.get())
  {
    wb->set_owner(this);
    if (!wb->wet()) return;
    this->vector_flag = 1;
    this->size_vector = WallBridges::NVECTOR;
    this->global_freq = 1;
    this->extvector = 0;
    this->local_flag = 1;
    this->size_local_cols = WallBridges::NROW;
    this->local_freq = 1;
    this->size_local_rows = 0;
    this->restart_global = 1;    // the wall's liquid and counters
    this->restart_peratom = 1;
    // the record's part of an exchange; a style adds what its parent leaves uncounted
    this->maxexchange += WallBridges::NEXCHANGE;
    wb->grow(this->atom->nmax);
  }
  // the wall bridges go with the base WallLiquidArgs
  ~CapillaryWallGran() override = default;

  WallBridges *wb;

  // ---- the style's geometry ----
  // the wall of this step (where the parent has moved it), before any atom
  virtual void wall_of_step() = 0;
  // atom i's gap to the wall (surface to sphere surface), the unit normal from the wall
  // to the sphere centre and the wall's velocity there (n and vw come in as zeros);
  // false: no point of the wall within the atom's reach
  virtual bool wall_point(int i, double &gap, double *n, double *vw) = 0;
  // init(): an ERROR if the parent's wall is one the bridges cannot use
  virtual void check_wall() {}

 private:
  // the liquid bridges of this step: each owned atom of the group that the wall bridges
  // want (none when no atom of the rank can need the wall), at its wall point
  void bridges()
  {
    wall_of_step();
    if (wb->begin_step(this->groupbit)) {
      const int *mask = this->atom->mask;
      const int nlocal = this->atom->nlocal;
      for (int i = 0; i < nlocal; i++) {
        if (!(mask[i] & this->groupbit) || !wb->wants(i)) continue;
        double gap = 0.0;
        double n[3] = {0.0, 0.0, 0.0};
        double vw[3] = {0.0, 0.0, 0.0};
        if (wall_point(i, gap, n, vw))
          wb->apply(i, gap, n, vw);
        else
          wb->apart(i);
      }
    }
    wb->end_step();
  }

  // a per-atom restart size: the parent's (its count, or nothing), plus the record
  int with_record(int n) const
  {
    if (!wb->wet()) return n;
    return (n ? n : 1) + WallBridges::NRESTART;
  }
};

}    // namespace LAMMPS_NS

#endif
