#include "core/base/line_reader.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "core/base/file_loc.h"

namespace urushi {
namespace {

TEST(FileLoc, ShowsWhatIsKnown) {
  EXPECT_EQ(FileLoc({"a.obj", 3, 7}).text(), "a.obj:3:7");
  EXPECT_EQ(FileLoc({"a.obj", 3, 0}).text(), "a.obj:3");
  EXPECT_EQ(FileLoc({"a.obj", 0, 7}).text(), "a.obj");  // a column without its line means nothing
  EXPECT_EQ(error_at(FileLoc{"t.table", 12, 0}, "bad axis").message, "t.table:12: bad axis");
  EXPECT_EQ(error_at(FileLoc{"", 0, 0}, "bad axis").message, "bad axis");
}

TEST(LineReader, SplitsLfAndCrlfLinesAndCountsThem) {
  LineReader reader("one\r\ntwo\n\nfour", "f.txt");
  std::vector<std::string> lines;
  for (std::string_view line; reader.next(line);) lines.emplace_back(line);
  EXPECT_EQ(lines, (std::vector<std::string>{"one", "two", "", "four"}));
  EXPECT_EQ(reader.line_number(), 4);
  EXPECT_EQ(reader.error("late").message, "f.txt:4: late");
}

TEST(LineReader, ATrailingEndStartsNoExtraLine) {
  LineReader reader("a\n", "f.txt");
  std::string_view line;
  ASSERT_TRUE(reader.next(line));
  EXPECT_EQ(line, "a");
  EXPECT_FALSE(reader.next(line));
  EXPECT_EQ(reader.line_number(), 1);
}

TEST(LineReader, EmptyTextHasNoLines) {
  LineReader reader("", "f.txt");
  std::string_view line;
  EXPECT_FALSE(reader.next(line));
  EXPECT_EQ(reader.error("empty").message, "f.txt: empty");
}

TEST(LineReader, PiecesContinueTheLineCount) {
  LineReader reader("a\nb\n", "f.obj");
  std::vector<std::string> lines;
  for (std::string_view line; reader.next(line);) lines.emplace_back(line);
  reader.continue_with("c\r\nd");
  for (std::string_view line; reader.next(line);) lines.emplace_back(line);
  EXPECT_EQ(lines, (std::vector<std::string>{"a", "b", "c", "d"}));
  EXPECT_EQ(reader.error("late").message, "f.obj:4: late");
  reader.continue_with("");
  std::string_view line;
  EXPECT_FALSE(reader.next(line));
  EXPECT_EQ(reader.line_number(), 4);
}

TEST(LineReader, ErrorOnAnEarlierLine) {
  LineReader reader("f 1 2 3\nv 0 0 0\n", "f.obj");
  std::string_view line;
  while (reader.next(line)) {
  }
  EXPECT_EQ(reader.error_on(1, "face index out of range").message, "f.obj:1: face index out of range");
  EXPECT_EQ(LineReader("", "").error_on(3, "x").message, ":3: x");
}

TEST(SplitWords, SpacesAndTabsSeparate) {
  using Words = std::vector<std::string_view>;
  EXPECT_EQ(split_words("  psi 8\tcentred  "), (Words{"psi", "8", "centred"}));
  EXPECT_EQ(split_words(""), Words{});
  EXPECT_EQ(split_words(" \t "), Words{});
  EXPECT_EQ(split_words("a\rb"), (Words{"a\rb"}));  // only spaces and tabs separate
}

}  // namespace
}  // namespace urushi
