/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   Plugin entry point: registers every style of src/PAIR_CAPILLARY.
------------------------------------------------------------------------- */

#include "lammpsplugin.h"
#include "version.h"

#include "compute_agglomerate_contacts.h"
#include "compute_capillary_bridges.h"
#include "fix_agglomerate.h"
#include "fix_capillary_bridge.h"
#include "fix_capillary_wet.h"
#include "fix_wall_gran_capillary.h"
#include "fix_wall_gran_region_capillary.h"
#include "pair_gran_hooke_history_capillary.h"
#include "pair_granular_capillary.h"

using namespace LAMMPS_NS;

namespace {

// the creators LAMMPS calls: the new style as a pointer to its kind's base class (a style
// class with several bases does not start with its Fix part, so no void * in between)
template <class T> Pair *pair_creator(LAMMPS *lmp)
{
  return new T(lmp);
}

template <class Base, class T> Base *style_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new T(lmp, argc, argv);
}

struct Style {
  const char *kind, *name, *info;
  lammpsplugin_factory1 *v1;    // pair styles, made from (lmp)
  lammpsplugin_factory2 *v2;    // fixes and computes, from (lmp, argc, argv)
};

template <class T> Style pair(const char *name, const char *info)
{
  return {"pair", name, info, (lammpsplugin_factory1 *) &pair_creator<T>, nullptr};
}

template <class T> Style fix(const char *name, const char *info)
{
  return {"fix", name, info, nullptr, (lammpsplugin_factory2 *) &style_creator<Fix, T>};
}

template <class T> Style compute(const char *name, const char *info)
{
  return {"compute", name, info, nullptr, (lammpsplugin_factory2 *) &style_creator<Compute, T>};
}

}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  const Style styles[] = {
      pair<PairGranularCapillary>(
          "granular/capillary",
          "granular contacts with capillary bridges and lubrication (CAPILLARY)"),
      pair<PairGranHookeHistoryCapillary>(
          "gran/hooke/history/capillary",
          "gran/hooke/history contacts with capillary bridges and lubrication (CAPILLARY)"),
      fix<FixCapillaryBridge>("CAPILLARY/BRIDGE",
                              "internal store of capillary bridges (CAPILLARY)"),
      fix<FixCapillaryWet>("capillary/wet",
                           "new atoms of a group start with free liquid (CAPILLARY)"),
      fix<FixAgglomerate>(
          "agglomerate",
          "tracks the wet agglomerate: breakage, erosion, elongation (CAPILLARY)"),
      fix<FixWallGranCapillary>("wall/gran/capillary",
                                "fix wall/gran with liquid bridges to the wall (CAPILLARY)"),
      fix<FixWallGranRegionCapillary>(
          "wall/gran/region/capillary",
          "fix wall/gran/region with liquid bridges to the region's surface (CAPILLARY)"),
      compute<ComputeAgglomerateContacts>(
          "agglomerate/contacts",
          "forces at contacts between dry particles and the agglomerate (CAPILLARY)"),
      compute<ComputeCapillaryBridges>(
          "capillary/bridges",
          "one row per liquid bridge: IDs, gap, volume, forces (CAPILLARY)"),
  };
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  for (const Style &s : styles) {
    lammpsplugin_t plugin;
    plugin.version = LAMMPS_VERSION;
    plugin.style = s.kind;
    plugin.name = s.name;
    plugin.info = s.info;
    plugin.author = "CAPILLARY developers";
    if (s.v1)
      plugin.creator.v1 = s.v1;
    else
      plugin.creator.v2 = s.v2;
    plugin.handle = handle;
    (*register_plugin)(&plugin, lmp);
  }
}
