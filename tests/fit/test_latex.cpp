// Macro names and number rounding for the paper's generated numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "latex.hpp"

namespace {

using namespace janssen::fit::latex;

TEST(MacroLetters, SpellsDigitsAndPointsAndCapitalisesTokens) {
  EXPECT_EQ(letters_only("D20_mu0.3"), "DTwoZeroMuZeroPointThree");
  EXPECT_EQ(letters_only("n45000"), "NFourFiveZeroZeroZero");
  EXPECT_EQ(letters_only("narrow-silo"), "NarrowSilo");
}

// Separators vanish, so "D2_0" and "D20" collide; the study refuses such a pair (tested in test_program.cpp).
TEST(MacroLetters, OddCharactersAreRejected) {
  EXPECT_THROW(letters_only("D20*"), std::invalid_argument);
  EXPECT_THROW(letters_only("--"), std::invalid_argument);
}

TEST(Rounding, TwoSignificantDigitsOfTheUncertainty) {
  EXPECT_EQ(rounded(981.234, 12.3), (std::pair<std::string, std::string>{"981", "12"}));
  EXPECT_EQ(rounded(0.51234, 0.0123), (std::pair<std::string, std::string>{"0.512", "0.012"}));
  EXPECT_EQ(rounded(-0.0004, 0.12).first, "0.00");  // no negative zero
  EXPECT_EQ(rounded(33.333, std::nan("")), (std::pair<std::string, std::string>{"33.3", "n/a"}));
  EXPECT_EQ(rounded(std::nan(""), 1.0).first, "n/a");  // the paper never prints nan
  EXPECT_EQ(significant(std::nan(""), 3), "n/a");
}

// The shared cases of the paper's formatter: the Python twin (study/scripts/texnumbers.py) is checked against
// the same file by tests/pipeline/number_format.sh, so both print one value as one string.
TEST(NumberFormat, SharedCasesAgree) {
  std::ifstream in(JANSSEN_NUMBER_FORMAT_CASES);
  ASSERT_TRUE(in) << "cannot read " << JANSSEN_NUMBER_FORMAT_CASES;
  int checked = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string x; std::getline(fields, x, '\t');) f.push_back(x);
    ASSERT_GE(f.size(), 4u) << line;
    const double a = std::strtod(f[1].c_str(), nullptr), b = std::strtod(f[2].c_str(), nullptr);
    if (f[0] == "significant") {
      EXPECT_EQ(significant(a, static_cast<int>(b)), f[3]) << line;
    } else if (f[0] == "rounded") {
      ASSERT_EQ(f.size(), 5u) << line;
      EXPECT_EQ(rounded(a, b), (std::pair<std::string, std::string>{f[3], f[4]})) << line;
    } else {
      EXPECT_EQ(plus_minus(a, b), f[3]) << line;
    }
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

// No generated number reads "nan" or "inf": a missing estimate is "n/a", with its reason in the macros.
TEST(NumberFormat, NonFiniteIsNotAvailable) {
  for (double x : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    EXPECT_EQ(significant(x, 3), "n/a");
    EXPECT_EQ(rounded(x, 1.0).first, "n/a");
  }
  MacroFile m;
  m.add_with_error("Lambda", "CaseB", std::nan(""), std::nan(""));
  m.add_with_error("Lambda", "CaseC", 4.0, HUGE_VAL);
  const std::string text = m.text("header");
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_EQ(text.find("inf"), std::string::npos) << text;
  EXPECT_NE(text.find("\\newcommand{\\LambdaPMCaseB}{n/a (no finite estimate)}"), std::string::npos) << text;
  EXPECT_NE(text.find("\\newcommand{\\LambdaPMCaseC}{4.00 (s.e.\\ n/a)}"), std::string::npos) << text;
}

TEST(MacroFile, RejectsInvalidAndDuplicateNames) {
  MacroFile m;
  m.add("SatStressCaseA", "1");
  EXPECT_THROW(m.add("SatStressCaseA", "2"), std::invalid_argument);
  EXPECT_THROW(m.add("Sat2", "2"), std::invalid_argument);
  m.add_with_error("Lambda", "CaseA", 33.3, 1.2);
  const std::string text = m.text("header");
  EXPECT_NE(text.find("\\newcommand{\\LambdaCaseA}{33.3}"), std::string::npos);
  EXPECT_NE(text.find("\\newcommand{\\LambdaErrCaseA}{1.2}"), std::string::npos);
  EXPECT_NE(text.find("\\newcommand{\\LambdaPMCaseA}{\\ensuremath{33.3 \\pm 1.2}}"), std::string::npos);
}

}  // namespace
