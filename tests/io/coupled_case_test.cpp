// Reading a coupled case at the edge (io/coupled_case.hpp): every rule the parts must agree on
// fails naming its key.
#include "io/coupled_case.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"

using namespace pebsim;

namespace {

const std::string mini_case = std::string(PEBSIM_SOURCE_DIR) + "/cases/mini/fhr-coupled.toml";

std::string mini_text() {
  std::ifstream in(mini_case);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The error of reading the mini case with `from` replaced by `to` (empty: no replacement) and
/// `extra` appended.
std::string error_with(const std::string& extra, const std::string& from = "",
                       const std::string& to = "") {
  std::string text = mini_text();
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  try {
    io::read_coupled_case(io::CaseFile::from_string(text + "\n" + extra, "bad.toml"));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CoupledCase, TheMiniCaseReads) {
  const io::CoupledCase k = io::read_coupled_case(io::CaseFile(mini_case));
  EXPECT_EQ(k.dem.pebble_count, 480);
  EXPECT_NEAR(k.fluid.pebble.diameter, 2.0 * k.dem.pebble.radius, 1e-12);
  EXPECT_EQ(k.path, mini_case);
  EXPECT_TRUE(io::is_coupled_case(io::CaseFile(mini_case)));
}

TEST(CoupledCase, PartsThatDisagreeFailNamingTheKey) {
  EXPECT_NE(error_with("[buoyancy]\nenabled = true\n").find("remove the [buoyancy] table"),
            std::string::npos);
  EXPECT_NE(error_with("[unknown_table]\nx = 1\n").find("unknown"), std::string::npos);
  EXPECT_NE(error_with("", "pebble_diameter = 0.06", "pebble_diameter = 0.05")
                .find("must equal twice [pebbles] radius"),
            std::string::npos);
  EXPECT_NE(error_with("", "[dem]\n", "[dem]\ngravity = [0.0, 0.0, -5.0]\n").find("gravity"),
            std::string::npos);
  EXPECT_EQ(error_with(""), "");
}
