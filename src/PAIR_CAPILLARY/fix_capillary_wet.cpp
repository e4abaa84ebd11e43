/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   fix capillary/wet: see fix_capillary_wet.h.  The liquid itself is given by
   the bridge store (FixCapillaryBridge::set_arrays), which clears every new
   atom first: one place, whatever the order of the fixes.
------------------------------------------------------------------------- */

#include "fix_capillary_wet.h"

#include "capillary_bridge_engine.h"

#include "error.h"
#include "force.h"
#include "pair.h"

#include <cmath>
#include <cstdlib>

using namespace LAMMPS_NS;
using namespace FixConst;

FixCapillaryWet::FixCapillaryWet(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), vliquid(0.0)
{
  if (narg != 4)
    error->all(FLERR, "Illegal fix capillary/wet command: expected 'fix ID group capillary/wet "
                      "V' (free liquid of each new atom)");
  char *end = nullptr;
  vliquid = strtod(arg[3], &end);
  if (end == arg[3] || *end != '\0')
    error->all(FLERR, "fix capillary/wet: liquid volume '{}' is not a number", arg[3]);
  if (!std::isfinite(vliquid) || vliquid <= 0.0)
    error->all(FLERR, "fix capillary/wet: liquid volume {} must be finite and > 0", arg[3]);
}

int FixCapillaryWet::setmask()
{
  return 0;
}

void FixCapillaryWet::init()
{
  if (!BridgeEngine::find(lmp))
    error->all(FLERR, "fix capillary/wet requires pair_style granular/capillary or gran/hooke/history/capillary");
}
