#include "avoidlab/cli/flag_parsing.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace avoidlab {
namespace {

constexpr long long kMax = std::numeric_limits<long long>::max();
constexpr long long kMin = std::numeric_limits<long long>::min();

TEST(ParseIntegerFlag, AcceptsDecimalIntegersInRange) {
  struct Case {
    const char* text;
    long long value;
  };
  for (const Case& c :
       {Case{"0", 0}, Case{"-0", 0}, Case{"7", 7}, Case{"100000000", 100000000},
        Case{"-3", -3}, Case{"9223372036854775807", kMax},
        Case{"-9223372036854775808", kMin}}) {
    long long value = 42;
    const Status s = ParseIntegerFlag("--n", c.text, kMin, kMax, "", value);
    EXPECT_TRUE(s.ok()) << c.text << ": " << s.reason();
    EXPECT_EQ(value, c.value) << c.text;
  }
}

TEST(ParseIntegerFlag, RefusesEverythingElseQuotingTheText) {
  for (const char* text :
       {"0x10", "1e3", "1.5", " 5",   "5 ",    "+5",    "010",
        "00",   "-",   "--5", "5-",   "1_000", "1,000", "0b1",
        "0o7",  "inf", "nan", "five", "٣",     "5\n",   "\t5"}) {
    long long value = 42;
    const Status s = ParseIntegerFlag("--runs", text, 1, 100000000,
                                      "monte_carlo.runs", value);
    ASSERT_FALSE(s.ok()) << "accepted '" << text << "'";
    EXPECT_EQ(s.reason(),
              "--runs '" + std::string(text) +
                  "': not a decimal integer (digits 0-9, optionally after "
                  "'-', no leading zeros); expected a decimal integer in "
                  "[1, 100000000] (monte_carlo.runs)");
    EXPECT_EQ(value, 42) << "changed by '" << text << "'";
  }
}

TEST(ParseIntegerFlag, EmptyIsAnError) {
  long long value = 42;
  const Status s = ParseIntegerFlag("--seed", "", 0, 9007199254740991LL,
                                    "monte_carlo.seed", value);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason(),
            "--seed '': empty value; expected a decimal integer in [0, "
            "9007199254740991] (monte_carlo.seed)");
  EXPECT_EQ(value, 42);
}

TEST(ParseIntegerFlag, OutOfRangeReportsTheTextNotAClampedNumber) {
  struct Case {
    const char* text;
    const char* message;
  };
  for (const Case& c : {
           Case{"9223372036854775808",
                "--run-index '9223372036854775808': value "
                "9223372036854775808 is out of range; allowed range [0, "
                "9223372036854775807]"},
           Case{"99999999999999999999",
                "--run-index '99999999999999999999': value "
                "99999999999999999999 is out of range; allowed range [0, "
                "9223372036854775807]"},
           Case{"-9223372036854775809",
                "--run-index '-9223372036854775809': value "
                "-9223372036854775809 is out of range; allowed range [0, "
                "9223372036854775807]"},
           Case{"-1",
                "--run-index '-1': value -1 is out of range; allowed range "
                "[0, 9223372036854775807]"},
       }) {
    long long value = 42;
    const Status s =
        ParseIntegerFlag("--run-index", c.text, 0, kMax, "", value);
    ASSERT_FALSE(s.ok()) << c.text;
    EXPECT_EQ(s.reason(), c.message);
    EXPECT_EQ(value, 42);
  }
}

TEST(ParseIntegerFlag, RangeErrorNamesTheKey) {
  long long value = 42;
  const Status s = ParseIntegerFlag("--runs", "100000001", 1, 100000000,
                                    "monte_carlo.runs", value);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason(),
            "--runs '100000001': monte_carlo.runs: value 100000001 is out of "
            "range; allowed range [1, 100000000]");
  // The bounds themselves are inside.
  EXPECT_TRUE(ParseIntegerFlag("--runs", "1", 1, 100000000, "k", value).ok());
  EXPECT_EQ(value, 1);
  EXPECT_TRUE(
      ParseIntegerFlag("--runs", "100000000", 1, 100000000, "k", value).ok());
  EXPECT_EQ(value, 100000000);
}

TEST(ParseIntegerFlag, LongTextIsCutInTheMessage) {
  const std::string digits(500, '9');
  long long value = 0;
  const Status s = ParseIntegerFlag("--runs", digits, 1, 10, "", value);
  ASSERT_FALSE(s.ok());
  EXPECT_LT(s.reason().size(), 300u);
  EXPECT_NE(s.reason().find("(500 bytes)"), std::string::npos) << s.reason();
}

TEST(RequireNonEmptyFlag, EmptyIsAnError) {
  EXPECT_TRUE(RequireNonEmptyFlag("--out", "d", "a directory").ok());
  EXPECT_TRUE(RequireNonEmptyFlag("--out", " ", "a directory").ok());
  const Status s = RequireNonEmptyFlag("--out", "", "a directory");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason(), "--out '': empty value; expected a directory");
}

TEST(QuoteFlagText, QuotesAsGivenAndCutsLongTexts) {
  EXPECT_EQ(QuoteFlagText(" 5"), "' 5'");
  EXPECT_EQ(QuoteFlagText(""), "''");
  const std::string long_text(121, 'x');
  EXPECT_EQ(QuoteFlagText(long_text),
            "'" + std::string(100, 'x') + "...' (121 bytes)");
  // A cut never splits a UTF-8 sequence.
  const std::string utf8 =
      std::string(99, 'x') + "\xc3\xa9" + std::string(22, 'y');
  EXPECT_EQ(QuoteFlagText(utf8),
            "'" + std::string(99, 'x') + "...' (123 bytes)");
}

}  // namespace
}  // namespace avoidlab
