// parse_expression (scenario numbers such as -pi/3) against the same arithmetic written in C++, and
// nearest_word (the "did you mean" of unknown keys).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "holotrack/io/yaml_reader.hpp"

namespace holotrack {
namespace {

using io::parse_expression;
using std::numbers::pi;

TEST(Expression, NumbersAndPiFractions) {
  // Each expected value is the same arithmetic in double, so equality is exact.
  EXPECT_EQ(parse_expression("0.5"), 0.5);
  EXPECT_EQ(parse_expression("-3"), -3.0);
  EXPECT_EQ(parse_expression("1e-10"), 1e-10);
  EXPECT_EQ(parse_expression("2.5E+3"), 2500.0);
  EXPECT_EQ(parse_expression(".25"), 0.25);
  EXPECT_EQ(parse_expression("pi"), pi);
  EXPECT_EQ(parse_expression("-pi/3"), -pi / 3);
  EXPECT_EQ(parse_expression("pi/6"), pi / 6);
  EXPECT_EQ(parse_expression("3*pi/4"), 3 * pi / 4);
  EXPECT_EQ(parse_expression(" 2 * ( pi / 8 ) + 1e-3 "), 2 * (pi / 8) + 1e-3);
  EXPECT_EQ(parse_expression("1 - 2 - 3"), (1.0 - 2.0) - 3.0);  // left associative
  EXPECT_EQ(parse_expression("8 / 4 / 2"), (8.0 / 4.0) / 2.0);
  EXPECT_EQ(parse_expression("1 + 2 * 3"), 7.0);  // precedence
  EXPECT_EQ(parse_expression("--1"), 1.0);
  EXPECT_EQ(parse_expression("-(pi/2)"), -pi / 2);
}

TEST(Expression, RefusesOtherText) {
  for (const char* text : {"", " ", "fast", "pi pi", "1 +", "(1", "1)", "2pi", "e5", "1e", "0x10", ".nan", ".inf",
                           "nan", "inf", "1,5", "pi/", "sin(1)", "true"})
    EXPECT_FALSE(parse_expression(text).has_value()) << "'" << text << "'";
}

TEST(Expression, OverflowIsInfiniteAndDivisionByZeroToo) {
  EXPECT_TRUE(std::isinf(*parse_expression("1e999")));
  EXPECT_TRUE(std::isinf(*parse_expression("1/0")));
  EXPECT_EQ(parse_expression("1e-999"), 0.0);
}

TEST(NearestWord, SuggestsCloseKeysOnly) {
  const std::vector<std::string> keys{"period_s", "duration_s", "position_only", "trajectory", "constraints",
                                      "alpha",    "k_b"};
  EXPECT_EQ(io::nearest_word("perod_s", keys), "period_s");  // a deletion
  EXPECT_EQ(io::nearest_word("aplha", keys), "alpha");       // a swap
  EXPECT_EQ(io::nearest_word("trajectroy", keys), "trajectory");
  EXPECT_EQ(io::nearest_word("k_bb", keys), "k_b");
  EXPECT_EQ(io::nearest_word("velocity", keys), "");  // nothing close
  EXPECT_EQ(io::nearest_word("xyz", keys), "");
}

}  // namespace
}  // namespace holotrack
