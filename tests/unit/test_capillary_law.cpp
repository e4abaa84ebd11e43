// Unit tests of the pure capillary-bridge physics in capillary_law.h.
//
// Every expected value below was computed by hand (arithmetic in the comment,
// evaluated with python3) and pasted as a literal; the tests never compare a
// function against itself except where a property (symmetry, scaling,
// continuity, sign) is the thing under test.  SI units throughout.

#include "capillary_kernel.h"
#include "capillary_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace Capillary;

// EXPECT_NEAR with a tolerance relative to the expected value.
#define EXPECT_REL(actual, expected) \
  EXPECT_NEAR((actual), (expected), RTOL * std::fabs(static_cast<double>(expected)))

namespace {

constexpr double RTOL = 1.0e-12;    // relative tolerance for hand-computed values

constexpr double GAMMA_WATER = 0.0728;    // N/m
constexpr double RI = 4.0e-4;             // m
constexpr double RJ = 6.0e-4;             // m

}    // namespace

// ---------------------------------------------------------------- kappa

TEST(CapillaryKappa, ZeroContactAngle)
{
  // 2 pi * 0.0728 * cos(0) = 0.457415890362674
  EXPECT_REL(kappa(GAMMA_WATER, 0.0), 0.457415890362674);
}

TEST(CapillaryKappa, ThirtyDegrees)
{
  // 2 pi * 0.0728 * cos(pi/6) = pi * 0.0728 * sqrt(3) = 0.396133781148753
  EXPECT_REL(kappa(GAMMA_WATER, PI / 6.0), 0.396133781148753);
}

TEST(CapillaryKappa, SmallAngleLimitIsContinuous)
{
  // cos(1e-7) = 1 - 5e-15: indistinguishable from theta = 0 at 1e-12.
  EXPECT_REL(kappa(GAMMA_WATER, 1.0e-7), 0.457415890362674);
  EXPECT_REL(kappa(GAMMA_WATER, -1.0e-7), 0.457415890362674);
  EXPECT_LE(kappa(GAMMA_WATER, 1.0e-7), kappa(GAMMA_WATER, 0.0));
}

// ---------------------------------------------------------------- radii

TEST(CapillaryRadius, GeometricAndHarmonic)
{
  // sqrt(4e-4 * 6e-4) = sqrt(2.4e-7) = 4.89897948556636e-4
  EXPECT_REL(geometric_radius(RI, RJ), 4.89897948556636e-4);
  // 2 * 4e-4 * 6e-4 / 1e-3 = 4.8e-4
  EXPECT_REL(harmonic_radius(RI, RJ), 4.8e-4);
  // equal radii: both means equal the radius
  EXPECT_REL(geometric_radius(5.0e-4, 5.0e-4), 5.0e-4);
  EXPECT_REL(harmonic_radius(5.0e-4, 5.0e-4), 5.0e-4);
}

TEST(CapillaryRadius, SizeRatioIsSymmetric)
{
  // 6e-4 / 4e-4 = 1.5 either way round
  EXPECT_REL(size_ratio(RI, RJ), 1.5);
  EXPECT_REL(size_ratio(RJ, RI), 1.5);
  EXPECT_DOUBLE_EQ(size_ratio(3.0e-4, 3.0e-4), 1.0);
}

TEST(CapillaryRadius, SizeFactor)
{
  // h(1) = 1, h(4) = 1/sqrt(4) = 0.5
  EXPECT_REL(size_factor(1.0), 1.0);
  EXPECT_REL(size_factor(4.0), 0.5);
}

// ---------------------------------------------------------------- decay length

TEST(CapillaryDecayLength, EqualRadii)
{
  // R' = 5e-4, r = 1, h = 1, V = 1e-12:
  // 0.9 * sqrt(1e-12 / 5e-4) = 0.9 * sqrt(2e-9) = 4.02492235949962e-5
  EXPECT_REL(decay_length(1.0e-12, 5.0e-4, 5.0e-4, 0.9), 4.02492235949962e-5);
}

TEST(CapillaryDecayLength, UnequalRadii)
{
  // Ri = 1e-4, Rj = 4e-4: R' = 2*4e-8/5e-4 = 1.6e-4, r = 4, h = 0.5, V = 1e-12:
  // 0.9 * 0.5 * sqrt(1e-12 / 1.6e-4) = 0.45 * sqrt(6.25e-9) = 3.55756236768943e-5
  EXPECT_REL(decay_length(1.0e-12, 1.0e-4, 4.0e-4, 0.9), 3.55756236768943e-5);
  EXPECT_REL(decay_length(1.0e-12, 4.0e-4, 1.0e-4, 0.9), 3.55756236768943e-5);
}

// ---------------------------------------------------------------- rupture distance

TEST(CapillaryRupture, ZeroAngleIsCubeRootOfVolume)
{
  // (1 + 0) * cbrt(1e-12) = 1e-4
  EXPECT_REL(rupture_distance(1.0e-12, 0.0), 1.0e-4);
  // cbrt(8e-12) = 2e-4
  EXPECT_REL(rupture_distance(8.0e-12, 0.0), 2.0e-4);
}

TEST(CapillaryRupture, ThirtyDegrees)
{
  // (1 + pi/12) * cbrt(1e-12) = 1.26179938779915e-4
  EXPECT_REL(rupture_distance(1.0e-12, PI / 6.0), 1.26179938779915e-4);
}

// ---------------------------------------------------------------- capillary force

namespace {
constexpr double KAP = 0.457415890362674;     // 2 pi 0.0728
constexpr double RGEO = 4.89897948556636e-4;  // sqrt(4e-4 * 6e-4)
constexpr double KR = 2.24087106325881e-4;    // KAP * RGEO
constexpr double LAMBDA = 4.0e-5;
}    // namespace

TEST(CapillaryForce, OverlapIsConstant)
{
  // kappa R = 0.457415890362674 * 4.89897948556636e-4 = 2.24087106325881e-4
  EXPECT_REL(capillary_force(-1.0e-6, KAP, RGEO, LAMBDA), KR);
  EXPECT_REL(capillary_force(-1.0e-4, KAP, RGEO, LAMBDA), KR);
  EXPECT_REL(capillary_force(0.0, KAP, RGEO, LAMBDA), KR);
}

TEST(CapillaryForce, ContinuousAtZeroGap)
{
  // exp(-1e-18 / 4e-5) = 1 - 2.5e-14
  EXPECT_REL(capillary_force(1.0e-18, KAP, RGEO, LAMBDA), KR);
}

TEST(CapillaryForce, DecayLengthGivesOneOverE)
{
  // kappa R / e = 2.24087106325881e-4 / 2.718281828459045 = 8.24370394488906e-5
  EXPECT_REL(capillary_force(LAMBDA, KAP, RGEO, LAMBDA), 8.24370394488906e-5);
}

// ---------------------------------------------------------------- lubrication

namespace {
constexpr double ETA = 1.0e-3;     // Pa s
constexpr double RLUB = 5.0e-4;    // m
constexpr double D0 = 4.0e-7;      // m, 5e-4 * d_min with d_min = 800 um
constexpr double VN = 0.01;        // m/s, closing
constexpr double F_AT_CONTACT = 2.94524311274043e-5;    // 1.5 pi R^2 eta vn / delta0

// the lubrication force as the bridge engine computes it (capillary_kernel.h), between
// two spheres of radius r, heavy enough that the bound m_eff / (Z dt) is far away
double lubrication_force(double gap, double vn, double eta, double r, double d0)
{
  LiquidCoeff c;
  c.cap = c.lub = 1;
  c.eta = eta;
  c.delta0 = d0;
  c.vbridge = 1.0e-12;
  c.derive();
  const BridgeConstants b = bridge_constants(c, c.vbridge, r, r, 1.0e6, 1.0e6, 1.0e-9);
  return lubrication_cached(gap, vn, 1, b);
}
}    // namespace

TEST(CapillaryLubrication, PositiveGap)
{
  // 1.5 pi (5e-4)^2 1e-3 0.01 / (1e-6 + 4e-7) = 1.178097245e-11 / 1.4e-6 = 8.41498032211552e-6
  EXPECT_REL(lubrication_force(1.0e-6, VN, ETA, RLUB, D0), 8.41498032211552e-6);
  // coefficient = force / vn
  EXPECT_REL(lubrication_coeff(1.0e-6, ETA, RLUB, D0), 8.41498032211552e-4);
}

TEST(CapillaryLubrication, OverlapUsesCutoff)
{
  // 1.5 pi (5e-4)^2 1e-3 0.01 / 4e-7 = 2.94524311274043e-5, for any gap <= 0
  EXPECT_REL(lubrication_force(0.0, VN, ETA, RLUB, D0), F_AT_CONTACT);
  EXPECT_REL(lubrication_force(-1.0e-6, VN, ETA, RLUB, D0), F_AT_CONTACT);
  EXPECT_REL(lubrication_force(-1.0e-4, VN, ETA, RLUB, D0), F_AT_CONTACT);
}

TEST(CapillaryLubrication, ContinuousAtZeroGap)
{
  // 1/(1e-20 + 4e-7) differs from 1/4e-7 by 2.5e-14 relative
  EXPECT_REL(lubrication_force(1.0e-20, VN, ETA, RLUB, D0), F_AT_CONTACT);
}

TEST(CapillaryLubrication, ScalesAsInverseCutoff)
{
  // delta0 / 10 -> 10x the contact force: 2.94524311274043e-4; / 1000 -> 2.94524311274043e-2
  EXPECT_REL(lubrication_force(0.0, VN, ETA, RLUB, D0 / 10.0), 2.94524311274043e-4);
  EXPECT_REL(lubrication_force(0.0, VN, ETA, RLUB, D0 / 1000.0), 2.94524311274043e-2);
}

TEST(CapillaryLubrication, SignFollowsNormalVelocity)
{
  EXPECT_GT(lubrication_force(1.0e-6, VN, ETA, RLUB, D0), 0.0);     // closing: repulsive
  EXPECT_LT(lubrication_force(1.0e-6, -VN, ETA, RLUB, D0), 0.0);    // opening: attractive
  EXPECT_EQ(lubrication_force(1.0e-6, 0.0, ETA, RLUB, D0), 0.0);
}

TEST(CapillaryLubrication, AntisymmetricInVelocity)
{
  for (double gap : {-1.0e-6, 0.0, 1.0e-7, 1.0e-6, 1.0e-4}) {
    EXPECT_EQ(lubrication_force(gap, -VN, ETA, RLUB, D0),
              -lubrication_force(gap, VN, ETA, RLUB, D0));
  }
}

// ---------------------------------------------------------------- liquid redistribution

TEST(CapillaryLiquidShare, SharesAddUpToBridgeVolume)
{
  // Ri = 1e-4, Rj = 4e-4: 1e-12 * 1/5 = 2e-13, 1e-12 * 4/5 = 8e-13
  const double vi = liquid_share(1.0e-12, 1.0e-4, 4.0e-4);
  const double vj = liquid_share(1.0e-12, 4.0e-4, 1.0e-4);
  EXPECT_REL(vi, 2.0e-13);
  EXPECT_REL(vj, 8.0e-13);
  EXPECT_NEAR(vi + vj, 1.0e-12, 4.0 * std::numeric_limits<double>::epsilon() * 1.0e-12);
}

TEST(CapillaryLiquidShare, EqualRadiiGiveHalf)
{
  EXPECT_REL(liquid_share(1.0e-12, 5.0e-4, 5.0e-4), 5.0e-13);
}

// ---------------------------------------------------------------- time steps

TEST(CapillaryTimeStep, UndampedContact)
{
  // k = 1e6, m = 1e-6: 2 sqrt(m/k) = 2 sqrt(1e-12) = 2e-6
  EXPECT_REL(critical_step_contact(1.0e6, 0.0, 1.0e-6), 2.0e-6);
}

TEST(CapillaryTimeStep, DampingReducesContactStep)
{
  // zeta = 0.8 / (2 sqrt(1e6 * 1e-6)) = 0.4;
  // (2 / 1e6) (sqrt(1.16) - 0.4) = 2e-6 * 0.677032961426901 = 1.3540659228538e-6
  const double dt = critical_step_contact(1.0e6, 0.8, 1.0e-6);
  EXPECT_REL(dt, 1.3540659228538e-6);
  EXPECT_LT(dt, critical_step_contact(1.0e6, 0.0, 1.0e-6));
  EXPECT_LT(critical_step_contact(1.0e6, 1.6, 1.0e-6), dt);
}

TEST(CapillaryTimeStep, DegenerateContactIsUnbounded)
{
  EXPECT_EQ(critical_step_contact(0.0, 0.8, 1.0e-6), HUGE_VAL);
  EXPECT_EQ(critical_step_contact(1.0e6, 0.8, 0.0), HUGE_VAL);
}

TEST(CapillaryTimeStep, Dashpot)
{
  // 2 m / c = 2 * 1e-6 / 0.8 = 2.5e-6
  EXPECT_REL(critical_step_dashpot(0.8, 1.0e-6), 2.5e-6);
  EXPECT_EQ(critical_step_dashpot(0.0, 1.0e-6), HUGE_VAL);
}

// The lubrication bound: m_eff / (Z dt), at least one bridge counted, and no bound
// without a time step.
TEST(LubricationBound, ValueAndLimits)
{
  EXPECT_DOUBLE_EQ(Capillary::lubrication_bound(2e-7, 1e-7, 1), 2.0);
  EXPECT_DOUBLE_EQ(Capillary::lubrication_bound(2e-7, 1e-7, 0), 2.0);
  EXPECT_DOUBLE_EQ(Capillary::lubrication_bound(2e-7, 1e-7, 4), 0.5);
  EXPECT_EQ(Capillary::lubrication_bound(2e-7, 0.0, 4), HUGE_VAL);
}

// What the bound is for (Gershgorin): an atom of mass m_i with Z bridges, each dashpot
// at the bound of its own pair, m_eff,k / (Z dt), gets sum_k c_k dt / m_i <= 1, whatever
// its partners' masses, so one explicit step cannot reverse its velocity.
TEST(LubricationBound, RowSumAtMostOne)
{
  const double dt = 1e-7;
  const double masses[] = {1e-9, 3e-8, 2e-7, 5e-6, 1e-4};
  for (double mi : masses)
    for (int z = 1; z <= 12; z++) {
      double row = 0.0;
      for (int k = 0; k < z; k++) {
        const double mj = masses[(k * 7 + z) % 5];
        const double meff = mi * mj / (mi + mj);
        row += Capillary::lubrication_bound(meff, dt, z) * dt / mi;
      }
      EXPECT_LE(row, 1.0) << "m_i " << mi << ", Z " << z;
      EXPECT_GT(row, 0.0);
    }
}
