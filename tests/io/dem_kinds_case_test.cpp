// The [pebbles.kindN] keys of a DEM case: per-kind restitution and friction with their defaults
// and errors, and the bed-fit checks with the kinds' radii (docs/case-file.md).
#include <gtest/gtest.h>

#include <string>

#include "../support/test_cases.hpp"
#include "core/error.hpp"
#include "io/dem_case.hpp"

using namespace pebsim;

namespace {
io::DemCase read(const std::string& extra) {
  return pebsim::testing::read_tiny_dem_case(extra, "kinds.toml");
}

std::string error_of(const std::string& extra) {
  return pebsim::testing::tiny_dem_case_error(extra, "kinds.toml");
}

const char* const two_kinds =
    "[pebbles.kind1]\nname = \"fuel\"\nfraction = 0.5\n"
    "[pebbles.kind2]\nname = \"graphite\"\nfraction = 0.5\n";
}  // namespace

TEST(DemKindsCase, KindContactsDefaultToTheSingleKindsValues) {
  const io::DemCase c =
      read(std::string("[dem.contact]\nrestitution = 0.4\nfriction = 0.3\n[dem.wall_contact]\n"
                       "restitution = 0.7\nfriction = 0.25\n") +
           two_kinds +
           "restitution = 0.9\nfriction = 0.5\nwall_restitution = 0.6\n"
           "wall_friction = 0.1\n");
  ASSERT_EQ(c.dem.kind_contacts.size(), 2u);
  const auto& a = c.dem.kind_contacts[0];
  EXPECT_EQ(a.restitution, 0.4);
  EXPECT_EQ(a.friction, 0.3);
  EXPECT_EQ(a.wall_restitution, 0.7);
  EXPECT_EQ(a.wall_friction, 0.25);
  const auto& b = c.dem.kind_contacts[1];
  EXPECT_EQ(b.restitution, 0.9);
  EXPECT_EQ(b.friction, 0.5);
  EXPECT_EQ(b.wall_restitution, 0.6);
  EXPECT_EQ(b.wall_friction, 0.1);
  EXPECT_EQ(c.dem.kind_pair_rule, dem::KindPairRule::mean);
  EXPECT_EQ(read(std::string("[dem.contact]\nkind_pair_rule = \"minimum\"\n") + two_kinds)
                .dem.kind_pair_rule,
            dem::KindPairRule::minimum);
  EXPECT_TRUE(read("").dem.kind_contacts.empty());  // no kinds: nothing per kind
  // The resolved TOML carries the kinds and reads back to the same values.
  const io::DemCase r =
      io::read_dem_case(io::CaseFile::from_string(io::resolved_toml(c), "resolved.toml"));
  ASSERT_EQ(r.kind_names.size(), 2u);
  EXPECT_EQ(r.kind_names[1], "graphite");
  EXPECT_EQ(r.dem.kind_contacts[1].wall_friction, 0.1);
  EXPECT_EQ(r.dem.kind_contacts[0].restitution, 0.4);
}

TEST(DemKindsCase, BadKindContactsNameTheKey) {
  const std::string e1 = error_of(std::string(two_kinds) + "restitution = 0.0\n");
  EXPECT_NE(e1.find("[pebbles.kind2] restitution"), std::string::npos) << e1;
  const std::string e2 = error_of(std::string(two_kinds) + "wall_friction = -0.1\n");
  EXPECT_NE(e2.find("[pebbles.kind2] wall_friction"), std::string::npos) << e2;
  const std::string e3 = error_of(std::string("[dem]\ntemperature = 600.0\n[dem.contact]\n"
                                              "friction_table = [[300.0, 0.5]]\n") +
                                  two_kinds + "friction = 0.3\n");
  EXPECT_NE(e3.find("[pebbles.kind2] friction"), std::string::npos) << e3;
  EXPECT_NE(e3.find("friction_table"), std::string::npos) << e3;
  const std::string e4 =
      error_of(std::string("[dem.contact]\nkind_pair_rule = \"max\"\n") + two_kinds);
  EXPECT_NE(e4.find("kind_pair_rule"), std::string::npos) << e4;
}

// [dem.contact] restitution_pairs / friction_pairs: by kind name, each pair once as (a < b) in
// the kinds' order, through the resolved TOML and back.
TEST(DemKindsCase, PairValuesAreReadByKindName) {
  const io::DemCase c =
      read(std::string("[dem.contact]\nrestitution_pairs = [[\"graphite\", \"fuel\", 0.7]]\n"
                       "friction_pairs = [[\"fuel\", \"graphite\", 0.35]]\n") +
           two_kinds);
  ASSERT_EQ(c.dem.restitution_pairs.size(), 1u);
  EXPECT_EQ(c.dem.restitution_pairs[0].a, 0);
  EXPECT_EQ(c.dem.restitution_pairs[0].b, 1);
  EXPECT_EQ(c.dem.restitution_pairs[0].value, 0.7);
  ASSERT_EQ(c.dem.friction_pairs.size(), 1u);
  EXPECT_EQ(c.dem.friction_pairs[0].value, 0.35);
  EXPECT_TRUE(read(two_kinds).dem.restitution_pairs.empty());
  const io::DemCase r =
      io::read_dem_case(io::CaseFile::from_string(io::resolved_toml(c), "resolved.toml"));
  ASSERT_EQ(r.dem.restitution_pairs.size(), 1u);
  EXPECT_EQ(r.dem.restitution_pairs[0].value, 0.7);
  ASSERT_EQ(r.dem.friction_pairs.size(), 1u);
  EXPECT_EQ(r.dem.friction_pairs[0].b, 1);
}

TEST(DemKindsCase, BadPairValuesNameTheKey) {
  const auto error = [](const std::string& contact, const std::string& kinds = two_kinds) {
    return error_of("[dem.contact]\n" + contact + kinds);
  };
  const std::string unknown = error("restitution_pairs = [[\"fuel\", \"moderator\", 0.7]]\n");
  EXPECT_NE(unknown.find("[dem.contact] restitution_pairs"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("'moderator' is not a kind"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("fuel, graphite"), std::string::npos) << unknown;
  const std::string twice =
      error("friction_pairs = [[\"fuel\", \"graphite\", 0.3], [\"graphite\", \"fuel\", 0.4]]\n");
  EXPECT_NE(twice.find("[dem.contact] friction_pairs"), std::string::npos) << twice;
  EXPECT_NE(twice.find("twice"), std::string::npos) << twice;
  const std::string range = error("restitution_pairs = [[\"fuel\", \"graphite\", 1.2]]\n");
  EXPECT_NE(range.find("restitution_pairs"), std::string::npos) << range;
  EXPECT_NE(range.find("must be in (0, 1]"), std::string::npos) << range;
  const std::string negative = error("friction_pairs = [[\"fuel\", \"graphite\", -0.1]]\n");
  EXPECT_NE(negative.find("must be >= 0"), std::string::npos) << negative;
  const std::string same = error("friction_pairs = [[\"fuel\", \"fuel\", 0.3]]\n");
  EXPECT_NE(same.find("names one kind twice"), std::string::npos) << same;
  const std::string none = error("restitution_pairs = [[\"fuel\", \"graphite\", 0.7]]\n", "");
  EXPECT_NE(none.find("[dem.contact] restitution_pairs"), std::string::npos) << none;
  EXPECT_NE(none.find("declares no kinds"), std::string::npos) << none;
  const std::string form = error("restitution_pairs = [[\"fuel\", 0.7]]\n");
  EXPECT_NE(form.find("[kind_a, kind_b, value] triples"), std::string::npos) << form;
  const std::string table = error_of(
      "[dem]\ntemperature = 600.0\n[dem.contact]\nfriction_table = [[300.0, 0.5]]\n"
      "friction_pairs = [[\"fuel\", \"graphite\", 0.3]]\n" +
      std::string(two_kinds));
  EXPECT_NE(table.find("[dem.contact] friction_pairs"), std::string::npos) << table;
  EXPECT_NE(table.find("friction_table"), std::string::npos) << table;
}

// The bed-fit checks take each kind's radius: in the tiny case's cylinder of radius 0.2 m, a kind
// of radius 0.12 m is wider than the wall radius allows (the [pebbles] radius, 0.03 m, fits), and
// 18 of 20 pebbles of radius 0.1 m need more bed than the 0.075 m^3 cavity; a mix of 5 and 3 cm
// pebbles fits.
TEST(DemKindsCase, TheBedFitChecksTakeTheKindsRadii) {
  const std::string wide = error_of(
      "[pebbles.kind1]\nfraction = 0.5\n[pebbles.kind2]\nname = \"big\"\nfraction = "
      "0.5\nradius = 0.12\n");
  EXPECT_NE(wide.find("[pebbles.kind2] radius = 0.12"), std::string::npos) << wide;
  EXPECT_NE(wide.find("kind 'big'"), std::string::npos) << wide;
  EXPECT_NE(wide.find("narrowest wall radius 0.2 m"), std::string::npos) << wide;
  const std::string full =
      error_of("[pebbles.kind1]\nfraction = 0.1\n[pebbles.kind2]\nfraction = 0.9\nradius = 0.1\n");
  EXPECT_NE(full.find("[pebbles] count = 20"), std::string::npos) << full;
  EXPECT_NE(full.find("kinds' mix"), std::string::npos) << full;
  const io::DemCase fits =
      read("[pebbles.kind1]\nfraction = 0.5\nradius = 0.05\n[pebbles.kind2]\nfraction = 0.5\n");
  EXPECT_EQ(fits.pebble.max_radius(), 0.05);
  EXPECT_EQ(io::largest_pebble_radius(fits), 0.05);
  EXPECT_NEAR(fits.insertion.region.z_min, 0.075, 1e-15);  // 1.5 radii of the largest kind
  EXPECT_NEAR(fits.insertion.region.z_max, 0.6 - 0.075, 1e-15);
  // The default skin is a fifth of the smallest kind's radius (resolved TOML).
  const io::DemCase small =
      read("[pebbles.kind1]\nfraction = 0.5\nradius = 0.01\n[pebbles.kind2]\nfraction = 0.5\n");
  EXPECT_NE(io::resolved_toml(small).find("skin = 0.002\n"), std::string::npos);
}

// Kinds mixed by exact count: counts summing to [pebbles] count (20 here), fractions count / 20
// for the mean volume and d_32, the DEM's and the resolved TOML's counts.
TEST(DemKindsCase, KindsMixedByCount) {
  const io::DemCase c = read(
      "[pebbles.kind1]\nname = \"fuel\"\ncount = 15\n"
      "[pebbles.kind2]\nname = \"graphite\"\ncount = 5\nradius = 0.025\n");
  EXPECT_EQ(c.pebble.counts, (std::vector<std::int64_t>{15, 5}));
  EXPECT_EQ(c.dem.kind_counts, c.pebble.counts);
  EXPECT_EQ(c.pebble.fractions, (std::vector<double>{0.75, 0.25}));
  EXPECT_TRUE(read(two_kinds).pebble.counts.empty());  // fractions: no counts
  const std::string resolved = io::resolved_toml(c);
  EXPECT_NE(resolved.find("count = 15\n"), std::string::npos) << resolved;
  EXPECT_EQ(resolved.find("fraction = "), std::string::npos) << resolved;
  const io::DemCase r = io::read_dem_case(io::CaseFile::from_string(resolved, "resolved.toml"));
  EXPECT_EQ(r.pebble.counts, c.pebble.counts);
}

// Bad counts name the key: a sum other than [pebbles] count, a zero count, a count beside a
// fraction in one kind or across kinds, a fraction left out.
TEST(DemKindsCase, BadCountsNameTheKey) {
  const auto kinds = [](const std::string& one, const std::string& two) {
    return "[pebbles.kind1]\nname = \"fuel\"\n" + one + "[pebbles.kind2]\nname = \"g\"\n" + two;
  };
  const std::string sum = error_of(kinds("count = 15\n", "count = 4\n"));
  EXPECT_NE(sum.find("[pebbles] count = 20"), std::string::npos) << sum;
  EXPECT_NE(sum.find("sum to 19"), std::string::npos) << sum;
  const std::string zero = error_of(kinds("count = 20\n", "count = 0\n"));
  EXPECT_NE(zero.find("[pebbles.kind2] count = 0"), std::string::npos) << zero;
  const std::string both = error_of(kinds("count = 15\nfraction = 0.75\n", "count = 5\n"));
  EXPECT_NE(both.find("[pebbles.kind1] count = 15"), std::string::npos) << both;
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
  const std::string mixed = error_of(kinds("count = 15\n", "fraction = 0.25\n"));
  EXPECT_NE(mixed.find("[pebbles.kind2] fraction = 0.25"), std::string::npos) << mixed;
  const std::string mixed2 = error_of(kinds("fraction = 0.75\n", "count = 5\n"));
  EXPECT_NE(mixed2.find("[pebbles.kind2] count = 5"), std::string::npos) << mixed2;
  const std::string none = error_of(kinds("fraction = 0.75\n", ""));
  EXPECT_NE(none.find("[pebbles.kind2] fraction"), std::string::npos) << none;
  EXPECT_NE(none.find("count"), std::string::npos) << none;
  const std::string real = error_of(kinds("count = 15.0\n", "count = 5\n"));
  EXPECT_NE(real.find("[pebbles.kind1] count = 15"), std::string::npos) << real;
  EXPECT_NE(real.find("integer"), std::string::npos) << real;
}
