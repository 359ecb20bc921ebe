// The one registry of named choices (core/named_choices.hpp), and every registered name in the
// case-file documentation.
#include "core/named_choices.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "dem/contact_law.hpp"
#include "dem/pair_kernel.hpp"
#include "fluid/models.hpp"
#include "fuel/materials.hpp"
#include "io/vtk_xml.hpp"

using namespace pebsim;

namespace {
enum class Colour { red, green };
const NamedChoices<Colour> colours{"colour", {{Colour::red, "red"}, {Colour::green, "green"}}};
}  // namespace

TEST(NamedChoices, NamesValuesAndTheErrorListingTheValidOnes) {
  EXPECT_EQ(colours.from_name("green"), Colour::green);
  EXPECT_EQ(colours.name(Colour::red), "red");
  EXPECT_EQ(colours.listed(), "red, green");
  try {
    colours.from_name("blue");
    FAIL() << "an unknown name was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "unknown colour 'blue'; valid: red, green");
  }
}

// docs/case-file.md is checked against the registries: each registered name appears there.
TEST(NamedChoices, EveryRegisteredNameIsDocumented) {
  std::ifstream in(std::string(PEBSIM_SOURCE_DIR) + "/docs/case-file.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::vector<const std::vector<std::string>*> all = {
      &dem::damping_models().names(),       &dem::tangential_models().names(),
      &dem::friction_caps().names(),        &fluid::drag_laws().names(),
      &fluid::nusselt_laws().names(),       &fluid::bed_conductivity_laws().names(),
      &fluid::coolant_laws().names(),       &fluid::pebble_laws().names(),
      &fluid::convection_schemes().names(), &fluid::axial_power_shapes().names(),
      &fluid::solid_conductions().names(),  &io::vtk_formats().names(),
      &fuel::conductivity_laws().names(),   &fuel::heat_capacity_laws().names(),
      &fuel::mixing_rules().names(),        &dem::simd_targets().names(),
      &fluid::flow_directions().names(),    &fluid::dispersion_laws().names(),
      &dem::kind_pair_rules().names(),      &fuel::graphite_correlations().names()};
  for (const auto* names : all)
    for (const std::string& n : *names) {
      std::string quoted = "\"";
      quoted += n;
      quoted += '"';
      std::string ticked = "`";
      ticked += n;
      ticked += '`';
      EXPECT_TRUE(doc.find(quoted) != std::string::npos || doc.find(ticked) != std::string::npos)
          << n << " is not in docs/case-file.md";
    }
}
