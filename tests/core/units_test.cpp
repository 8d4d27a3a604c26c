#include "blendem/core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blendem/core/constants.hpp"

namespace blendem {
namespace {

double si(const char* text, Dimension expected) {
  std::string error;
  auto q = parse_quantity(text, error);
  EXPECT_TRUE(q.has_value()) << text << ": " << error;
  if (!q) return NAN;
  EXPECT_TRUE(dimension_accepts(expected, q->dimension)) << text << " is " << to_string(q->dimension);
  return q->value_si;
}

TEST(Units, ConvertsTheSpecExamplesToSI) {
  EXPECT_DOUBLE_EQ(si("1.5 mm", dim::length), 1.5e-3);
  EXPECT_DOUBLE_EQ(si("20 rpm", dim::angular_velocity), 20 * 2 * kPi / 60);
  EXPECT_DOUBLE_EQ(si("2500 kg/m3", dim::density), 2500);
  EXPECT_DOUBLE_EQ(si("2.5 g/cm3", dim::density), 2500);
  EXPECT_DOUBLE_EQ(si("1e-5 s", dim::time), 1e-5);
  EXPECT_DOUBLE_EQ(si("1000 N/m", dim::stiffness), 1000);
  EXPECT_DOUBLE_EQ(si("1 kN/m", dim::stiffness), 1000);
  EXPECT_DOUBLE_EQ(si("9.81 m/s2", dim::acceleration), 9.81);
  EXPECT_DOUBLE_EQ(si("9.81 m/s^2", dim::acceleration), 9.81);
  EXPECT_DOUBLE_EQ(si("9.81 m*s-2", dim::acceleration), 9.81);
  EXPECT_DOUBLE_EQ(si("3 rad/s", dim::angular_velocity), 3);
  EXPECT_DOUBLE_EQ(si("3 1/s", dim::angular_velocity), 3);  // radians are dimensionless in SI
  EXPECT_DOUBLE_EQ(si("180 deg", dim::angle), kPi);
  EXPECT_DOUBLE_EQ(si("0.5", dim::none), 0.5);
}

TEST(Units, RejectsWrongDimensionsAndUnknownUnits) {
  std::string error;
  auto seconds = parse_quantity("1.5 s", error);
  ASSERT_TRUE(seconds);
  EXPECT_FALSE(dimension_accepts(dim::length, seconds->dimension));
  EXPECT_FALSE(dimension_accepts(dim::length, parse_quantity("3 deg", error)->dimension));
  EXPECT_FALSE(dimension_accepts(dim::time, parse_quantity("20 rpm", error)->dimension));
  EXPECT_FALSE(parse_quantity("1.5 furlong", error));
  EXPECT_NE(error.find("furlong"), std::string::npos);
  EXPECT_FALSE(parse_quantity("mm", error));
  EXPECT_FALSE(parse_quantity("1.5 m//s", error));
  EXPECT_FALSE(parse_quantity("inf m", error));
}

// A power that would overflow the dimension's exponents (found by the case
// parser's fuzzer: "1GPa01943662879" times -2 for the time exponent).
TEST(Units, RefusesPowersBeyondTwelve) {
  std::string error;
  EXPECT_DOUBLE_EQ(si("1 m12", {0, 12, 0, 0}), 1);
  EXPECT_DOUBLE_EQ(si("1 m-12", {0, -12, 0, 0}), 1);
  EXPECT_FALSE(parse_quantity("1 m13", error));
  EXPECT_NE(error.find("power 13 in unit 'm13' is beyond ±12"), std::string::npos) << error;
  EXPECT_FALSE(parse_quantity("1GPa01943662879", error));
  EXPECT_NE(error.find("beyond ±12"), std::string::npos) << error;
  EXPECT_FALSE(parse_quantity("1 s-99999999999", error));  // out of int range: a bad power
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace blendem
