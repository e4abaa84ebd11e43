// Unit tests of the closed-form laws in capillary_models.h (Willett 2000,
// Rabinovich 2005).  Expected values computed by hand from the published
// formulas (arithmetic in the comments, evaluated with python3); properties
// (limits, symmetry, monotonicity) tested as such.  SI units.

#include "capillary_models.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace Capillary;

#define EXPECT_REL(actual, expected, tol) \
  EXPECT_NEAR((actual), (expected), (tol) * std::fabs(static_cast<double>(expected)))

namespace {
constexpr double G = 0.0728, RI = 4.0e-4, RJ = 6.0e-4, V = 2.0e-11;
const double KAP = 2.0 * PI * G;              // theta = 0
const double RH = harmonic_radius(RI, RJ);    // 4.8e-4
}    // namespace

TEST(Willett, HandValues)
{
  // S* = 0.5 * 1e-5 * sqrt(4.8e-4 / 2e-11) = 0.0244948974278318
  // F = 2 pi 0.0728 * 4.8e-4 / (1 + 2.1 S* + 10 S*^2) = 2.07633318122335e-4
  EXPECT_REL(willett_force(1e-5, KAP, RH, V), 2.07633318122335e-4, 1e-12);
  // S* = 0.122474487139159, F = 1.56026283031061e-4
  EXPECT_REL(willett_force(5e-5, KAP, RH, V), 1.56026283031061e-4, 1e-12);
}

TEST(Willett, ContactAndOverlap)
{
  // gap <= 0: 2 pi gamma R' cos(theta)
  EXPECT_REL(willett_force(0.0, KAP, RH, V), KAP * RH, 1e-15);
  EXPECT_REL(willett_force(-1e-6, KAP, RH, V), KAP * RH, 1e-15);
  EXPECT_DOUBLE_EQ(willett_force(1e-300, KAP, RH, V), KAP * RH);
}

TEST(Willett, MonotoneUpToRupture)
{
  const double dr = rupture_distance(V, 0.0);
  double prev = willett_force(0.0, KAP, RH, V);
  for (int k = 1; k <= 20; k++) {
    const double f = willett_force(dr * k / 20.0, KAP, RH, V);
    EXPECT_LT(f, prev);
    prev = f;
  }
}

// Unequal spheres enter both laws through R' = 2 Ri Rj / (Ri + Rj): a hand value
// (2 * 4 * 6 / 10 = 4.8, in 1e-4 m) and its bounds min(Ri, Rj) < R' < 2 min(Ri, Rj)
TEST(HarmonicRadius, HandValueAndBounds)
{
  EXPECT_REL(harmonic_radius(RI, RJ), 4.8e-4, 1e-15);
  EXPECT_REL(harmonic_radius(RI, RI), RI, 1e-15);
  EXPECT_LT(harmonic_radius(RI, 100.0 * RI), 2.0 * RI);
  EXPECT_GT(harmonic_radius(RI, 1.01 * RI), RI);
}

TEST(Rabinovich, ImmersionDepthBothForms)
{
  // a = 2V/(pi R') ; d_sp(0) = sqrt(a)/2 = 8.14337519838200e-5
  EXPECT_REL(rabinovich_immersion(0.0, RH, V), 8.14337519838200e-5, 1e-12);
  // the published form (H/2)(-1 + sqrt(1 + 2V/(pi R H^2))) at H = 1e-5: 7.65871065926615e-5
  const double h = 1e-5;
  const double published = 0.5 * h * (-1.0 + std::sqrt(1.0 + 2.0 * V / (PI * RH * h * h)));
  EXPECT_REL(rabinovich_immersion(h, RH, V), published, 1e-12);
  EXPECT_REL(rabinovich_immersion(h, RH, V), 7.65871065926615e-5, 1e-12);
}

TEST(Rabinovich, HandValues)
{
  // H = 0, theta = 0: 2 pi g R' (1 + sin(a) sin(a)), alpha = 0.582500901228988
  EXPECT_REL(rabinovich_force(0.0, G, 0.0, RH, V), 2.86003981996111e-4, 1e-12);
  EXPECT_REL(rabinovich_force(1e-5, G, 0.0, RH, V), 2.69025580087864e-4, 1e-12);
  EXPECT_REL(rabinovich_force(1e-5, G, PI / 6.0, RH, V), 2.82621441334058e-4, 1e-12);
}

TEST(Rabinovich, LimitsAndSymmetry)
{
  // small bridge at contact: the second term vanishes, F -> 2 pi gamma R' cos(theta)
  const double tiny = 1e-24;
  // (the second term goes as alpha sin(theta), alpha ~ (V/R^3)^(1/4): 1e-4 here)
  EXPECT_REL(rabinovich_force(0.0, G, 0.3, RH, tiny), KAP * RH * std::cos(0.3), 1e-3);
  EXPECT_DOUBLE_EQ(rabinovich_force(-1e-6, G, 0.0, RH, V), rabinovich_force(0.0, G, 0.0, RH, V));
  // continuous at contact
  EXPECT_REL(rabinovich_force(1e-14, G, 0.0, RH, V), rabinovich_force(0.0, G, 0.0, RH, V), 1e-8);
}
