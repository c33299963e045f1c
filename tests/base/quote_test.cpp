// core/base/quote.h: input quoted in a message stays on one line, cannot drive the terminal, and is cut at a
// stated length without splitting a character.
#include "core/base/quote.h"

#include <gtest/gtest.h>

#include <string>

namespace urushi {
namespace {

TEST(Quoted, LineBreaksEscapesAndQuotesAreShownEscaped) {
  EXPECT_EQ(quote_input("ti\ntle\tX"), "\"ti\\ntle\\tX\"");
  EXPECT_EQ(quote_input("\x1b[31mred"), "\"\\x1b[31mred\"");
  EXPECT_EQ(quote_input("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(quote_input(std::string("nul\0byte", 8)), "\"nul\\x00byte\"");
  EXPECT_EQ(quote_input("del\x7f"), "\"del\\x7f\"");
}

TEST(Quoted, C1ControlsAndBrokenUtf8AreEscapedButJapaneseIsKept) {
  EXPECT_EQ(quote_input("\xc2\x9b"
                        "2J"),
            "\"\\xc2\\x9b2J\"");                                                       // the one-byte CSI, as UTF-8
  EXPECT_EQ(quote_input("\xe8\x92\x94\xe7\xb5\xb5"), "\"\xe8\x92\x94\xe7\xb5\xb5\"");  // 蒔絵
  EXPECT_EQ(quote_input("\xe8\x92"), "\"\\xe8\\x92\"");  // a sequence cut short by the file
  EXPECT_EQ(quote_input("\x80"), "\"\\x80\"");
}

TEST(Quoted, LongInputIsCutAtTheStatedLengthInCharacters) {
  const std::string key(500'000, 'k');
  const std::string shown = quote_input(key);
  EXPECT_EQ(shown, "\"" + std::string(kQuotedInputChars, 'k') + "...\"");
  EXPECT_EQ(quote_input(std::string(kQuotedInputChars, 'k')), "\"" + std::string(kQuotedInputChars, 'k') + "\"");
  std::string kanji;
  for (int i = 0; i < 100; ++i) kanji += "\xe6\xbc\x86";  // 漆
  const std::string cut = quote_input(kanji, 3);
  EXPECT_EQ(cut, "\"\xe6\xbc\x86\xe6\xbc\x86\xe6\xbc\x86...\"");
}

TEST(QuoteToken, SingleQuotesEscapedAndCutAlike) {
  EXPECT_EQ(quote_token("x7"), "'x7'");
  EXPECT_EQ(quote_token(""), "''");
  EXPECT_EQ(quote_token(std::string_view("a\r\0\x80\x7f'", 6)), "'a\\r\\x00\\x80\\x7f\\''");
  EXPECT_EQ(quote_token(std::string(kQuotedInputChars, 'z')), "'" + std::string(kQuotedInputChars, 'z') + "'");
  EXPECT_EQ(quote_token(std::string(kQuotedInputChars + 1, 'z')), "'" + std::string(kQuotedInputChars, 'z') + "...'");
}

TEST(PrintableMessage, EscapesControlsKeepsQuotesAndCapsTheLength) {
  EXPECT_EQ(printable_message("a.json: key \"x\"\nnext"), "a.json: key \"x\"\\nnext");
  EXPECT_EQ(printable_message(std::string(10'000'000, 'r')).size(), kMessageChars + 3);
}

}  // namespace
}  // namespace urushi
