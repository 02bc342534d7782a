// Macro names and number rounding for the paper's generated numbers.
#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_EQ(rounded(12345.0, 678.0), (std::pair<std::string, std::string>{"12350", "680"}));
  EXPECT_EQ(rounded(-0.0004, 0.12).first, "0.00");  // no negative zero
  EXPECT_EQ(rounded(33.333, std::nan("")), (std::pair<std::string, std::string>{"33.3", "n/a"}));
  EXPECT_EQ(rounded(std::nan(""), 1.0).first, "n/a");  // the paper never prints nan
  EXPECT_EQ(significant(std::nan(""), 3), "n/a");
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
