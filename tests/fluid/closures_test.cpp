// Reference values of each correlation (one model, one check).
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "fluid/closures/coolant_properties.hpp"
#include "fluid/closures/de_klerk_porosity.hpp"
#include "fluid/closures/ergun_drag.hpp"
#include "fluid/closures/graphite_properties.hpp"
#include "fluid/closures/kta_drag.hpp"
#include "fluid/closures/kta_nusselt.hpp"
#include "fluid/closures/wakao_nusselt.hpp"
#include "fluid/closures/zehner_schlunder_bauer.hpp"
#include "fluid/models.hpp"
#include "fluid/settings.hpp"

using namespace pebsim;
using namespace pebsim::fluid;

TEST(Closures, ErgunGivesTheSpecPressureDrop) {
  // eps dp/dz = beta u: 1.87 kPa over 1.8 m at U = 0.04 m/s (SPEC section 4).
  const double eps = 0.39, U = 0.04, u = U / eps;
  const auto b = ErgunDrag::evaluate({}, eps, u, 1950, 0.01, 0.06);
  EXPECT_NEAR(b.beta * u / eps * 1.8, 1873.0, 5.0);
  const auto b2 = ErgunDrag::evaluate({}, eps, 0.01 / eps, 1950, 0.01, 0.06);
  EXPECT_NEAR(b2.beta * 0.01 / eps / eps * 1.8, 150.0, 5.0);
}

TEST(Closures, KtaDragDerivativeIsConsistent) {
  const double eps = 0.39, s = 0.1, h = 1e-6;
  const auto a = KtaDrag::evaluate({}, eps, s, 1950, 0.01, 0.06);
  const auto p = KtaDrag::evaluate({}, eps, s + h, 1950, 0.01, 0.06);
  EXPECT_NEAR(a.dbeta_dslip, (p.beta - a.beta) / h, 1e-4 * a.dbeta_dslip);
  // Same order as Ergun in its range.
  const auto e = ErgunDrag::evaluate({}, eps, s, 1950, 0.01, 0.06);
  EXPECT_NEAR(a.beta / e.beta, 1.0, 0.5);
}

TEST(Closures, WakaoAndKtaNusselt) {
  // Re = 468, Pr = 24: Nu = 2 + 1.1 * 24^(1/3) * 468^0.6.
  EXPECT_NEAR(WakaoNusselt::evaluate({}, 468, 24, 0.39),
              2 + 1.1 * std::cbrt(24.0) * std::pow(468.0, 0.6), 1e-12);
  EXPECT_NEAR(WakaoNusselt::evaluate({}, 0, 24, 0.39), 2.0, 1e-15);
  EXPECT_GT(KtaNusselt::evaluate({}, 468, 24, 0.39), 50.0);
}

TEST(Closures, ZehnerSchlunderBauerNearSpecValue) {
  // SPEC section 3: ~5.9 W/(m K) at 850 K for k_s = 8, eps = 0.39, emissivity 0.8.
  EXPECT_NEAR(ZehnerSchlunderBauer::evaluate({}, 0.39, 850, 8, 1, 0.06), 5.9, 0.1);
  // Radiation makes it grow with temperature.
  EXPECT_GT(ZehnerSchlunderBauer::evaluate({}, 0.39, 1000, 8, 1, 0.06),
            ZehnerSchlunderBauer::evaluate({}, 0.39, 800, 8, 1, 0.06));
}

TEST(Closures, DeKlerkShape) {
  const DeKlerkPorosity::Params p{0.39};
  EXPECT_DOUBLE_EQ(DeKlerkPorosity::evaluate(p, 0.0), 1.0);
  EXPECT_NEAR(DeKlerkPorosity::evaluate(p, 0.59), 0.25, 0.02);
  EXPECT_NEAR(DeKlerkPorosity::evaluate(p, 1.0), 0.6, 0.05);
  EXPECT_NEAR(DeKlerkPorosity::evaluate(p, 8.0), 0.39, 0.005);
}

TEST(Closures, FlibeProperties) {
  const auto s = FlibeCoolant::evaluate({}, 900.0);
  EXPECT_NEAR(s.density, 2413 - 0.4884 * 900, 1e-12);
  EXPECT_NEAR(s.viscosity, 1.16e-4 * std::exp(3755.0 / 900), 1e-15);
  EXPECT_NEAR(s.conductivity, 1.08, 1e-12);
}

TEST(Models, UnknownNameListsValidOnes) {
  EXPECT_EQ(drag_laws().from_name("kta"), DragLaw::kta);
  EXPECT_EQ(drag_laws().name(DragLaw::ergun), "ergun");
  try {
    drag_laws().from_name("stokes");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ergun, kta"), std::string::npos) << e.what();
  }
}

TEST(Closures, GraphiteSpecificHeatMatchesJanaf) {
  // Butland & Maddison (1973) against the JANAF graphite heat capacity: 8.517 J/(mol K) at
  // 298.15 K, 21.610 at 1000 K, 23.85 at 1500 K (M = 12.011 g/mol).
  const double molar = 1000.0 / 12.011;
  EXPECT_NEAR(GraphiteSpecificHeat::evaluate({}, 298.15), 8.517 * molar, 0.01 * 8.517 * molar);
  EXPECT_NEAR(GraphiteSpecificHeat::evaluate({}, 1000.0), 21.610 * molar, 0.03 * 21.610 * molar);
  EXPECT_NEAR(GraphiteSpecificHeat::evaluate({}, 1500.0), 23.85 * molar, 0.03 * 23.85 * molar);
  // The correlation's own value at 773 K (1595 J/(kg K)), and clamping outside 200-3500 K.
  EXPECT_NEAR(GraphiteSpecificHeat::evaluate({}, 773.0), 1595.0, 1.0);
  EXPECT_EQ(GraphiteSpecificHeat::evaluate({}, 4000.0), GraphiteSpecificHeat::evaluate({}, 3500.0));
  PebbleMaterial paper, graphite;
  graphite.law = PebbleLaw::graphite;
  EXPECT_EQ(paper.specific_heat_at(1000.0), 1800.0);
  EXPECT_NEAR(graphite.specific_heat_at(1000.0), 1759.2, 0.1);
  EXPECT_EQ(graphite.conductivity_at(1000.0), paper.conductivity);
  EXPECT_EQ(pebble_laws().from_name("graphite"), PebbleLaw::graphite);
}
