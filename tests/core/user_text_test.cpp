// The user's text in messages: at most 80 characters of it, control bytes
// and bytes that are not UTF-8 written out; and which names may name a run.
#include "blendem/core/user_text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace blendem {
namespace {

TEST(UserText, ShortTextIsShownAsItIs) {
  EXPECT_EQ(shortened("reference"), "reference");
  EXPECT_EQ(in_quotes("1.5 mm"), "'1.5 mm'");
  EXPECT_EQ(shortened("café ö"), "café ö");  // UTF-8 stays, counted by characters
  EXPECT_EQ(shortened(std::string(80, 'a')), std::string(80, 'a'));
}

TEST(UserText, LongTextIsCutAtEightyCharactersAndSaysHowLongItWas) {
  EXPECT_EQ(shortened(std::string(81, 'a')), std::string(80, 'a') + "… (81 characters in all)");
  EXPECT_EQ(in_quotes(std::string(1000, 'b')), "'" + std::string(80, 'b') + "…' (1000 characters in all)");
  // 100 two-byte characters: 80 of them, 160 bytes.
  std::string e;
  for (int i = 0; i < 100; ++i) e += "é";
  EXPECT_EQ(shortened(e).substr(0, 160), e.substr(0, 160));
  EXPECT_NE(shortened(e).find("(100 characters in all)"), std::string::npos);
}

TEST(UserText, ControlBytesAndBrokenUtf8AreWrittenOut) {
  EXPECT_EQ(shortened("a\tb\x1b[2J"), "a\\x09b\\x1B[2J");
  EXPECT_EQ(shortened("\x7f"), "\\x7F");
  EXPECT_EQ(shortened("\xff\xfe"), "\\xFF\\xFE");
  EXPECT_EQ(shortened("x\xc3"), "x\\xC3");               // a sequence cut short
  EXPECT_EQ(shortened("\xc0\xaf"), "\\xC0\\xAF");        // an overlong '/'
  EXPECT_EQ(shortened("\xed\xa0\x80"), "\\xED\\xA0\\x80");  // a surrogate
}

TEST(UserText, ARunNameIsAPlainFolderName) {
  for (const char* ok : {"reference", "paper_3-3.v2", "a+b", "_x", "9", "CamelCase"}) EXPECT_EQ(run_name_problem(ok), "") << ok;
  EXPECT_EQ(run_name_problem(std::string(100, 'n')), "");
  for (const char* bad : {"", ".", "..", ".hidden", "-rf", "../x", "a/b", "a b", "tab\t", "café", "x\\y", "a:b"})
    EXPECT_NE(run_name_problem(bad), "") << bad;
  EXPECT_NE(run_name_problem(std::string(101, 'n')).find("at most 100"), std::string::npos);
  EXPECT_NE(run_name_problem("a/b").find("holds '/'"), std::string::npos) << run_name_problem("a/b");
}

}  // namespace
}  // namespace blendem
