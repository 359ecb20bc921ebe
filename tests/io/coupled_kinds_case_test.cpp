// Pebble kinds in a coupled case (io/coupled_case.hpp, io/fuel_config.hpp): one list of kinds,
// the DEM's [pebbles.kindN] each with its fuel zones (docs/fuel.md, "Pebble kinds").
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/kind_draw.hpp"
#include "fuel/bed_fuel.hpp"
#include "io/coupled_case.hpp"

using namespace pebsim;

namespace {

std::string mini_text() {
  std::ifstream in(std::string(PEBSIM_SOURCE_DIR) + "/cases/mini/fhr-coupled.toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The mini coupled case with `pebbles` added to [pebbles] (e.g. kind_seed), `extra` appended,
/// `from` replaced by `to` and a DEM step that fits kinds down to 2 cm.
std::string text_with(const std::string& extra, const std::string& pebbles = "",
                      const std::string& from = "", const std::string& to = "") {
  std::string text = mini_text();
  const std::string anchor = "poisson_ratio = 0.3\n";
  text.replace(text.find(anchor), anchor.size(), anchor + pebbles);
  const std::string step = "time_step = 5.0e-5";  // within the smaller kinds' Rayleigh limit
  text.replace(text.find(step), step.size(), "time_step = 2.0e-5");
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text + "\n" + extra;
}

io::CoupledCase read(const std::string& text) {
  return io::read_coupled_case(io::CaseFile::from_string(text, "kinds.toml"));
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

const char* const fuel_and_graphite =
    "[pebbles.kind1]\nname = \"fuel\"\nfraction = 0.8\n"
    "[pebbles.kind2]\nname = \"graphite\"\nfraction = 0.2\nfuel_radius = 0.0\n";

}  // namespace

// The fuel's kinds are the DEM's: their names, fractions and seed; a kind's zones default to
// [fuel]'s rule scaled to its radius (the standard 2.5/3, or [fuel]'s annular radii), its zone
// densities to its density; a graphite kind has one zone and no power share.
TEST(CoupledKindsCase, TheFuelKindsAreTheDemKinds) {
  const io::CoupledCase k = read(text_with(
      "[fuel]\ncore_radius = 0.024\nfuel_radius = 0.027\n"
      "[pebbles.kind1]\nname = \"annular\"\nfraction = 0.5\npower_share = 1.5\n"
      "[pebbles.kind2]\nname = \"small\"\nfraction = 0.3\nradius = 0.02\ndensity = 1700.0\n"
      "[pebbles.kind3]\nname = \"moderator\"\nfraction = 0.2\nfuel_radius = 0.0\n",
      "kind_seed = 9\n"));
  const auto& s = k.fuel.settings;
  ASSERT_EQ(s.kinds.size(), 3u);
  EXPECT_TRUE(s.dem_kinds);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(s.fractions, k.dem.pebble.fractions);
  EXPECT_EQ(s.kinds[0].name, "annular");
  ASSERT_EQ(s.kinds[0].zones.size(), 3u);
  EXPECT_DOUBLE_EQ(s.kinds[0].zones[0].outer_radius, 0.024);
  EXPECT_DOUBLE_EQ(s.kinds[0].zones[1].outer_radius, 0.027);
  EXPECT_DOUBLE_EQ(s.kinds[0].radius(), 0.03);
  ASSERT_EQ(s.kinds[1].zones.size(), 3u);  // scaled to 2 cm: 1.6 / 1.8 / 2.0 cm
  EXPECT_NEAR(s.kinds[1].zones[0].outer_radius, 0.016, 1e-15);
  EXPECT_NEAR(s.kinds[1].zones[1].outer_radius, 0.018, 1e-15);
  EXPECT_DOUBLE_EQ(s.kinds[1].radius(), 0.02);
  EXPECT_EQ(s.kinds[1].zones[1].material.density, 1700.0);
  EXPECT_EQ(s.kinds[0].zones[1].material.density, 1857.0);
  ASSERT_EQ(s.kinds[2].zones.size(), 1u);
  EXPECT_FALSE(s.kinds[2].has_fuel());
  EXPECT_EQ(s.power_shares, (std::vector<double>{1.5, 1.0, 0.0}));
  // Two radii: the closures take each cell's d_32; [fluid] pebble_diameter (given: 0.06) is kept.
  EXPECT_TRUE(k.coupling.settings.cell_sauter_diameter);
  EXPECT_EQ(k.fluid.pebble.diameter, 0.06);
}

// The standard default: fuel zone 2.5/3 of each kind's radius.
TEST(CoupledKindsCase, StandardZonesScaleToTheKindsRadius) {
  const io::CoupledCase k = read(text_with(
      "[pebbles.kind1]\nfraction = 0.5\n[pebbles.kind2]\nfraction = 0.5\nradius = 0.024\n", "",
      "pebble_diameter = 0.06\n", ""));
  const auto& s = k.fuel.settings;
  ASSERT_EQ(s.kinds.size(), 2u);
  EXPECT_EQ(s.kinds[0].name, "kind1");
  EXPECT_NEAR(s.kinds[0].zones[0].outer_radius, 0.025, 1e-15);
  EXPECT_NEAR(s.kinds[1].zones[0].outer_radius, 0.02, 1e-15);
  EXPECT_TRUE(s.power_shares == (std::vector<double>{1.0, 1.0}));
  // No [fluid] pebble_diameter: the mix's Sauter diameter 2 sum f r^3 / sum f r^2.
  const double d32 =
      2.0 * (0.03 * 0.03 * 0.03 + 0.024 * 0.024 * 0.024) / (0.03 * 0.03 + 0.024 * 0.024);
  EXPECT_NEAR(k.fluid.pebble.diameter, d32, 1e-15);
}

// One way to mix: [fuel]'s graphite_pebble_fraction (and its mix_seed) with [pebbles.kindN] is
// refused; zones of a graphite kind, a core outside the fuel, a wrong one-radius diameter and
// unlike densities in a transient run fail naming their key.
TEST(CoupledKindsCase, ConflictsFailNamingTheKey) {
  const std::string two =
      text_with(std::string(fuel_and_graphite) + "[fuel]\ngraphite_pebble_fraction = 0.2\n");
  EXPECT_NE(error_of(two).find("graphite_pebble_fraction"), std::string::npos) << error_of(two);
  EXPECT_NE(error_of(two).find("one list of kinds"), std::string::npos);
  EXPECT_NE(error_of(text_with(std::string(fuel_and_graphite) + "[fuel]\nmix_seed = 3\n"))
                .find("mix_seed"),
            std::string::npos);
  const std::string core = error_of(text_with(
      "[pebbles.kind1]\nfraction = 0.5\n[pebbles.kind2]\nfraction = 0.5\nfuel_radius = 0.0\n"
      "core_radius = 0.01\n"));
  EXPECT_NE(core.find("pebbles.kind2"), std::string::npos) << core;
  EXPECT_NE(core.find("core_radius"), std::string::npos) << core;
  const std::string share = error_of(text_with(
      "[pebbles.kind1]\nfraction = 0.5\n[pebbles.kind2]\nfraction = 0.5\nfuel_radius = 0.0\n"
      "power_share = 2.0\n"));
  EXPECT_NE(share.find("power_share"), std::string::npos) << share;
  const std::string inside =
      error_of(text_with("[fuel]\ncore_radius = 0.02\n[pebbles.kind1]\nfraction = 1.0\n"
                         "fuel_radius = 0.015\n"));
  EXPECT_NE(inside.find("must be below fuel_radius"), std::string::npos) << inside;
  const std::string one = error_of(text_with("[pebbles.kind1]\nfraction = 1.0\nradius = 0.025\n"));
  EXPECT_NE(one.find("pebble_diameter"), std::string::npos) << one;
  EXPECT_NE(one.find("0.05"), std::string::npos) << one;
  const std::string dense =
      "[pebbles.kind1]\nfraction = 0.5\n[pebbles.kind2]\nfraction = 0.5\n"
      "density = 1800.0\n";
  EXPECT_EQ(error_of(text_with(dense)), "(no error)");  // steady: no solid heat storage
  const std::string transient =
      error_of(text_with(dense, "", "mode = \"steady\"", "mode = \"transient\"\nend_time = 1.0"));
  EXPECT_NE(transient.find("pebbles.kind2"), std::string::npos) << transient;
  EXPECT_NE(transient.find("density"), std::string::npos) << transient;
  EXPECT_EQ(error_of(text_with(fuel_and_graphite)), "(no error)");
}

// cases/fhr-annular-pebbles.toml declares its fuel and graphite pebbles as [pebbles.kind1] and
// [pebbles.kind2]: read against the same case with [fuel] graphite_pebble_fraction = 0.2 and
// mix_seed = 1 (its earlier form), the fuel kinds (names, zones, materials), fractions and seed
// are equal, and the DEM kinds are [pebbles]' radius, density, material and contact: the same
// bed by the same draw (the mini twin's runs are compared byte for byte in
// tests/simulation/coupled_kinds_run_test.cpp).
TEST(CoupledKindsCase, TheAnnularCaseIsItsEarlierGraphiteFractionMix) {
  const std::string path = std::string(PEBSIM_SOURCE_DIR) + "/cases/fhr-annular-pebbles.toml";
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string now = ss.str();
  std::string earlier = now;
  const auto a = earlier.find("kind_seed = 1\n"), b = earlier.find("[dem]\n");
  ASSERT_NE(a, std::string::npos);
  earlier.erase(a, b - a);
  const std::string mixing = "mixing = \"chiew-glandt\"\n";
  earlier.replace(earlier.find(mixing), mixing.size(),
                  mixing + "graphite_pebble_fraction = 0.2\nmix_seed = 1\n");
  const io::CoupledCase k = read(now), e = read(earlier);
  ASSERT_TRUE(e.dem.kind_names.empty());
  const auto &s = k.fuel.settings, &t = e.fuel.settings;
  EXPECT_EQ(s.fractions, t.fractions);
  EXPECT_EQ(s.seed, t.seed);
  ASSERT_EQ(s.kinds.size(), t.kinds.size());
  for (std::size_t q = 0; q < s.kinds.size(); ++q) {
    EXPECT_EQ(s.kinds[q].name, t.kinds[q].name);
    ASSERT_EQ(s.kinds[q].zones.size(), t.kinds[q].zones.size()) << q;
    for (std::size_t z = 0; z < s.kinds[q].zones.size(); ++z) {
      const auto &x = s.kinds[q].zones[z], &y = t.kinds[q].zones[z];
      EXPECT_EQ(x.outer_radius, y.outer_radius);
      EXPECT_EQ(x.role, y.role);
      EXPECT_EQ(x.material.density, y.material.density);
      for (double T : {600.0, 900.0, 1200.0})
        EXPECT_EQ(x.material.conductivity.at(T), y.material.conductivity.at(T));
    }
  }
  EXPECT_EQ(s.power_shares, (std::vector<double>{1.0, 0.0}));
  for (std::size_t q = 0; q < 2; ++q) {
    EXPECT_EQ(k.dem.pebble.kinds[q].radius, e.dem.pebble.radius);
    EXPECT_EQ(k.dem.pebble.kinds[q].density, e.dem.pebble.density);
    EXPECT_EQ(k.dem.dem.kind_materials[q].youngs_modulus, e.dem.dem.pebble_material.youngs_modulus);
    EXPECT_EQ(k.dem.dem.kind_materials[q].poisson_ratio, e.dem.dem.pebble_material.poisson_ratio);
    EXPECT_EQ(k.dem.dem.kind_contacts[q].restitution, e.dem.dem.pebble_contact.restitution);
    EXPECT_EQ(k.dem.dem.kind_contacts[q].friction, e.dem.dem.pebble_contact.friction);
  }
  EXPECT_EQ(k.dem.dem.kind_fractions, s.fractions);
  EXPECT_EQ(k.dem.dem.kind_seed, s.seed);
  EXPECT_EQ(k.dem.dem.time_step, e.dem.dem.time_step);
  EXPECT_EQ(k.dem.dem.skin, e.dem.dem.skin);
  EXPECT_EQ(k.dem.insertion.region.z_min, e.dem.insertion.region.z_min);
  EXPECT_EQ(k.dem.insertion.region.z_max, e.dem.insertion.region.z_max);
  EXPECT_FALSE(k.coupling.settings.cell_sauter_diameter);
  EXPECT_EQ(k.fluid.pebble.diameter, e.fluid.pebble.diameter);
}

// Kinds mixed by count: the fuel's kinds take the DEM's counts (and seed), so the fuel's kind of
// every pebble id is the DEM's, with exactly the counted fuel and graphite pebbles.
TEST(CoupledKindsCase, TheFuelKindsTakeTheDemCounts) {
  const io::CoupledCase k =
      read(text_with("[pebbles.kind1]\nname = \"fuel\"\ncount = 400\n"
                     "[pebbles.kind2]\nname = \"graphite\"\ncount = 80\nfuel_radius = 0.0\n",
                     "kind_seed = 4\n"));
  const auto& s = k.fuel.settings;
  EXPECT_EQ(s.counts, (std::vector<std::int64_t>{400, 80}));
  EXPECT_EQ(s.counts, k.dem.dem.kind_counts);
  EXPECT_EQ(s.seed, 4u);
  std::int64_t graphite = 0;
  for (std::int64_t id = 0; id < 480; ++id) {
    const int q = fuel::kind_of(id, s.seed, s.fractions, s.counts);
    ASSERT_EQ(q,
              draw_kind(id, k.dem.dem.kind_seed, k.dem.dem.kind_fractions, k.dem.dem.kind_counts));
    graphite += q == 1;
    EXPECT_EQ(s.kinds[q].has_fuel(), q == 0);
  }
  EXPECT_EQ(graphite, 80);
}

// A kind's own constant c_p (`[pebbles.kindN] specific_heat`, all its zones): the heat its
// profile stores, hence its share of a transient's solid heat (docs/fuel.md, "The profiles as the
// store"), is m c_p dT with that c_p; the other kinds keep [fuel]'s.
TEST(CoupledKindsCase, AKindsOwnSpecificHeatIsTheHeatItsProfileStores) {
  const io::CoupledCase k =
      read(text_with("[pebbles.kind1]\nname = \"fuel\"\nfraction = 0.8\n"
                     "[pebbles.kind2]\nname = \"graphite\"\nfraction = 0.2\nfuel_radius = 0.0\n"
                     "specific_heat = 710.0\n"));
  const auto& s = k.fuel.settings;
  ASSERT_EQ(s.kinds.size(), 2u);
  EXPECT_EQ(s.kinds[1].zones[0].material.heat_capacity.value, 710.0);
  EXPECT_EQ(s.kinds[0].zones[0].material.heat_capacity.value,
            k.fluid.pebble.specific_heat);  // [fuel]'s, from [properties.pebble]
  const double R = s.kinds[1].radius(), mass = 4.0 / 3.0 * 3.14159265358979 * R * R * R *
                                               s.kinds[1].zones[0].material.density;
  const fuel::PebbleConduction graphite(s.kinds[1], s.nodes), fuel_kind(s.kinds[0], s.nodes);
  const std::vector<double> hot(static_cast<std::size_t>(s.nodes), 873.0);
  EXPECT_NEAR(graphite.heat_content(hot, 773.0), mass * 710.0 * 100.0, 1e-9 * mass * 71000.0);
  EXPECT_NEAR(fuel_kind.heat_content(hot, 773.0) / graphite.heat_content(hot, 773.0),
              k.fluid.pebble.specific_heat / 710.0, 1e-12);
  EXPECT_NE(error_of(text_with("[pebbles.kind1]\nfraction = 1.0\nspecific_heat = -5.0\n"))
                .find("specific_heat"),
            std::string::npos);
}
