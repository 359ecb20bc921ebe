// Pebble materials (fuel/materials.hpp) and the TRISO sub-model (fuel/triso.hpp).
#include "fuel/materials.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "fuel/conduction.hpp"
#include "fuel/triso.hpp"

using namespace pebsim;
using namespace pebsim::fuel;

TEST(Conductivity, TableKirchhoffIsTheExactIntegralAndInverts) {
  const auto k = Conductivity::table({600.0, 1000.0, 1400.0}, {30.0, 20.0, 15.0});
  EXPECT_DOUBLE_EQ(k.at(800.0), 25.0);
  EXPECT_DOUBLE_EQ(k.at(100.0), 30.0);
  EXPECT_DOUBLE_EQ(k.at(2000.0), 15.0);
  // int_600^1200 k = 400 * 25 + 200 * 18.75
  EXPECT_NEAR(k.kirchhoff(1200.0) - k.kirchhoff(600.0), 400 * 25.0 + 200 * 18.75, 1e-9);
  EXPECT_NEAR(k.mean(600.0, 1200.0), (400 * 25.0 + 200 * 18.75) / 600.0, 1e-12);
  for (double T : {550.0, 777.0, 1300.0, 1600.0})
    EXPECT_NEAR(k.inverse_kirchhoff(k.kirchhoff(T)), T, 1e-9);
}

// The KFA/THERMIX matrix graphite k(T, fluence) of the HTR-10 benchmark (IAEA-TECDOC-1694 Tab.
// 2.9; Gao & Shi 2002 sec. 3.3.4): k = 1.2768 ((0.06829 - 0.3906e-4 t) / (D + 1.931e-4 t +
// 0.105) + 1.228e-4 t + 0.042) W/(cm K), t in C, D in 1e21 per cm^2 (= 1e25 per m^2). The values
// below were evaluated from the printed formula in Python (independently of this code; the same
// four points were evaluated independently again in an open-source HTR-10 model's test,
// outram-park's TECDOC-1694 module): the unirradiated 46.16 W/(m K) at 450 C, the fall with
// fluence, the holds below 450 C and above D = 2.5, and the table within 3.3e-5 of the formula.
TEST(Conductivity, ThermixHtr10FallsWithFastFluence) {
  const double to_K = 273.15;
  EXPECT_NEAR(thermix_htr10_k(450.0 + to_K, 0.0), 46.160754783272104, 1e-12);
  EXPECT_NEAR(thermix_htr10_k(1000.0 + to_K, 0.0), 33.561242664877554, 1e-12);
  EXPECT_NEAR(thermix_htr10_k(1000.0 + to_K, 2.5e25), 22.37545707387156, 1e-12);
  EXPECT_NEAR(thermix_htr10_k(800.0 + to_K, 1.0e25), 21.66098227326834, 1e-12);
  EXPECT_NEAR(thermix_htr10_k(600.0 + to_K, 0.5e25), 22.714642326199264, 1e-12);
  // Held as printed: t at 450 C below 450 C, D at 2.5 above 2.5; and (our choice) t at 1300 C
  // above the stated range.
  EXPECT_EQ(thermix_htr10_k(300.0 + to_K, 0.0), thermix_htr10_k(450.0 + to_K, 0.0));
  EXPECT_EQ(thermix_htr10_k(900.0 + to_K, 5e25), thermix_htr10_k(900.0 + to_K, 2.5e25));
  EXPECT_EQ(thermix_htr10_k(1500.0 + to_K, 1e24), thermix_htr10_k(1300.0 + to_K, 1e24));
  // Irradiation lowers k at every temperature of the range.
  for (double t = 450.0; t <= 1300.0; t += 50.0)
    EXPECT_LT(thermix_htr10_k(t + to_K, 1e25), thermix_htr10_k(t + to_K, 1e24)) << t;
  for (const double fluence : {0.0, 1e24, 1e25, 3e25}) {
    const Conductivity law = Conductivity::thermix_htr10(fluence);
    EXPECT_EQ(law.law, ConductivityLaw::table);
    for (double T = 600.0; T < 1800.0; T += 3.7)
      EXPECT_NEAR(law.at(T), thermix_htr10_k(T, fluence), 3.3e-5 * thermix_htr10_k(T, fluence))
          << T << " " << fluence;
  }
}

TEST(HeatCapacity, ButlandMaddisonEnthalpyIsTheIntegralOfCp) {
  HeatCapacity c;
  c.law = HeatCapacityLaw::butland_maddison;
  // Simpson over 300..1500 K.
  const int n = 2000;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double T = 300.0 + 1200.0 * i / n;
    sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * c.at(T);
  }
  EXPECT_NEAR(c.enthalpy(1500.0), sum * 1200.0 / n / 3.0, 1e-6 * c.enthalpy(1500.0));
  EXPECT_DOUBLE_EQ(c.enthalpy(300.0), 0.0);
}

// Both rules are exact at their ends and agree with the dilute limit k/k_m = 1 + 3 b phi.
TEST(MixingRules, LimitsAndTheDiluteLimit) {
  const double km = 15.0, kp = 2.0;
  EXPECT_DOUBLE_EQ(maxwell_eucken(km, kp, 0.0), km);
  EXPECT_NEAR(maxwell_eucken(km, kp, 1.0), kp, 1e-12);
  EXPECT_DOUBLE_EQ(chiew_glandt(km, kp, 0.0), km);
  const double b = (kp - km) / (kp + 2 * km), phi = 1e-4;
  EXPECT_NEAR(maxwell_eucken(km, kp, phi) / km, 1 + 3 * b * phi, 1e-7);
  EXPECT_NEAR(chiew_glandt(km, kp, phi) / km, 1 + 3 * b * phi, 1e-7);
  // At phi = 0.4 the two differ (Chiew-Glandt's particle interactions): the rules are distinct.
  EXPECT_GT(std::abs(chiew_glandt(km, kp, 0.4) - maxwell_eucken(km, kp, 0.4)), 0.01);
  const auto mixed =
      mixed_conductivity(MixingRule::maxwell_eucken, Conductivity::constant(km), kp, 0.3);
  EXPECT_DOUBLE_EQ(mixed.value, maxwell_eucken(km, kp, 0.3));
}

// The analytic kernel rise against the conduction solver on the particle itself (kernel as a
// heated zone, the coatings as unheated shells).
TEST(Triso, KernelRiseMatchesConductionThroughTheParticle) {
  const TrisoParticle p;
  const double q = 1.2e7;  // fuel-zone power density [W/m^3]
  PebbleStructure s;
  Material kernel;
  kernel.conductivity = Conductivity::constant(p.kernel_conductivity);
  s.zones.push_back({p.kernel_radius, ZoneRole::fuel, kernel});
  for (const auto& l : p.layers) {
    Material m;
    m.conductivity = Conductivity::constant(l.conductivity);
    s.zones.push_back({l.outer_radius, ZoneRole::graphite, m});
  }
  PebbleConduction c(s, 400);
  std::vector<double> T(c.nodes(), 0.0);
  const double particle_power = q * sphere_volume(p.outer_radius()) / p.packing_fraction;
  c.solve_steady(T, 0.0, particle_power);
  EXPECT_NEAR(p.kernel_rise(q) / T[0], 1.0, 1e-4);
  EXPECT_GT(p.kernel_rise(q), 5.0);  // of the order of 10 K at the paper's powers
}

TEST(Triso, CoatedSphereConductivityIsUniformForEqualLayers) {
  TrisoParticle p;
  p.kernel_conductivity = 4.0;
  for (auto& l : p.layers) l.conductivity = 4.0;
  EXPECT_NEAR(p.effective_conductivity(), 4.0, 1e-12);
  const TrisoParticle d;
  EXPECT_GT(d.effective_conductivity(), 0.5);
  EXPECT_LT(d.effective_conductivity(), 30.0);
}
