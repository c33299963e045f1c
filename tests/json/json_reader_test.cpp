// core/json/json_reader.h, the schema reader every JSON format shares: syntax errors placed at file:line:column,
// "<file>: <path>: <problem>" with the first problem kept, unknown keys with the nearest allowed one, typed
// members left at their defaults when absent or wrong, and the two wordings of a range.
#include "core/json/json_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/base/quote.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;

Json doc(const std::string& text) {
  return *parse_json(text, "t.json");
}

TEST(ParseJson, SyntaxErrorsNameLineAndColumn) {
  const auto e = parse_json("{\n  \"a\": 1\n  \"b\": 2\n}\n", "dir/t.json");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().message,
            "dir/t.json:3:5: syntax error while parsing object - unexpected string literal; expected '}'");
  const auto end = parse_json("", "t.json");
  EXPECT_EQ(end.error().message.rfind("t.json:1:1: syntax error while parsing value - unexpected end of input", 0), 0u);
}

// 100,000 levels of [ once crashed a kiosk reloading its exhibit, in the recursion that prints a value: the
// depth is refused before nlohmann or any recursive code sees the text, at the bracket that goes too deep.
TEST(ParseJson, DeepNestingIsRefusedAtTheBracket) {
  std::string deep = "{\"a\": \"[[[[\", \"b\":\n" + std::string(100000, '[');
  const auto e = parse_json(deep, "deep.json");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().message, "deep.json:2:64: nested deeper than 64 levels of [ ] and { }");  // "{" is level 1
  std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_TRUE(parse_json(ok, "ok.json")) << parse_json(ok, "ok.json").error().message;
  EXPECT_FALSE(parse_json("[" + ok + "]", "one-more.json"));
}

// A number beyond double's range was nlohmann's out_of_range, which nothing caught: the program aborted.
TEST(ParseJson, ANumberBeyondDoubleIsAnError) {
  const auto e = parse_json("{\"exposure\": 1e400}", "big.json");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().message, "big.json: number overflow parsing '1e400'");
}

// nlohmann keeps the last of two equal keys silently; one of the two values is a mistake.
TEST(ParseJson, ADuplicateKeyIsAnErrorNamingItAndWhere) {
  const auto e = parse_json("{\"a\": {\"x\": 1, \"y\": [{\"x\": 2}],\n \"x\": 3}}", "twice.json");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().message, "twice.json:2:2: key \"x\" appears twice in one object");
  // The same key written with an escape is the same key.
  const auto escaped = parse_json(R"({"title": 1, "\u0074itle": 2})", "escaped.json");
  ASSERT_FALSE(escaped);
  EXPECT_EQ(escaped.error().message, "escaped.json:1:14: key \"title\" appears twice in one object");
  // Equal keys in different objects, and keys that are strings inside arrays or values, are fine.
  EXPECT_TRUE(parse_json(R"({"a": {"k": 1}, "b": {"k": 1}, "c": ["k", "k"], "d": "k", "k": 0})", "ok.json"));
}

// A key from the file is shown escaped and cut: a message stays one line and a terminal is never driven by it.
TEST(JsonReader, OddKeysAreQuotedEscapedAndCut) {
  const Json d = doc("{\"ti\\ntle\\u001b[31mX\": 1}");
  JsonReader r("odd.json", RangeWording::kMustBe);
  r.object(d, "", {"title"});
  ASSERT_TRUE(r.failed());
  EXPECT_EQ(r.error().message, "odd.json: [\"ti\\ntle\\x1b[31mX\"]: unknown key 'ti\\ntle\\x1b[31mX' (allowed: title)");
  const Json big = Json::object({{std::string(500'000, 'k'), 1}});
  JsonReader long_key("big.json", RangeWording::kMustBe);
  long_key.object(big, "", {"title"});
  ASSERT_TRUE(long_key.failed());
  EXPECT_LT(long_key.error().message.size(), 250u);
  EXPECT_NE(long_key.error().message.find(std::string(kQuotedInputChars, 'k') + "...'"), std::string::npos);
}

TEST(Range, TextAndInterval) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ((Range{0, inf, true}.text()), "> 0");
  EXPECT_EQ((Range{0, inf}.text()), ">= 0");
  EXPECT_EQ((Range{0, 1, true}.text()), "in (0, 1]");
  EXPECT_EQ((Range{-90, 90}.interval()), "[-90, 90]");
  EXPECT_FALSE((Range{0, inf}.holds(inf)));
  EXPECT_TRUE((Range{0, 1, true}.holds(1.0)));
  EXPECT_FALSE((Range{0, 1, true}.holds(0.0)));
}

TEST(JsonReader, KeepsTheFirstProblemOnly) {
  JsonReader r("t.json", RangeWording::kMustBe);
  const Json d = doc(R"({"a": "x", "b": -1})");
  float a = 5, b = 6;
  r.number(&d, "", "a", Range{0, 1}, a);
  r.number(&d, "", "b", Range{0, 1}, b);
  ASSERT_TRUE(r.failed());
  EXPECT_EQ(r.error().message, "t.json: a: expected a number, got a string \"x\"");
  EXPECT_EQ(a, 5);
  EXPECT_EQ(b, 6);  // later reads are no-ops
}

TEST(JsonReader, TheTwoWordingsOfARange) {
  const Json d = doc(R"({"n": {"speed": 500}})");
  JsonReader exhibit("t.json", RangeWording::kOutOfRange), coat("t.json", RangeWording::kMustBe);
  float speed = 0;
  exhibit.number(exhibit.sub_object(&d, "", "n", {"speed"}), "n", "speed", Range{-90, 90}, speed);
  coat.number(coat.sub_object(&d, "", "n", {"speed"}), "n", "speed", Range{-90, 90}, speed);
  EXPECT_EQ(exhibit.error().message, "t.json: n.speed: 500 is out of range [-90, 90]");
  EXPECT_EQ(coat.error().message, "t.json: n.speed: must be in [-90, 90], got 500");
  EXPECT_EQ(speed, 0);
}

TEST(JsonReader, UnknownKeysNameTheNearestAllowedOne) {
  const Json d = doc(R"({"pieces": [{"textur": 1}]})");
  JsonReader r("t.json", RangeWording::kOutOfRange);
  const Json* top = r.object(d, "", {"pieces"});
  ASSERT_TRUE(top);
  const Json* pieces = r.array(top, "", "pieces", 1, 4, "pieces");
  ASSERT_TRUE(pieces);
  EXPECT_FALSE(r.object((*pieces)[0], JsonReader::element("pieces", 0), {"name", "texture"}));
  EXPECT_EQ(r.error().message, "t.json: pieces[0].textur: unknown key 'textur' (did you mean 'texture'?)");
  JsonReader far("t.json", RangeWording::kOutOfRange);
  far.object(doc(R"({"sound": 1})"), "", {"name", "texture"});
  EXPECT_EQ(far.error().message, "t.json: sound: unknown key 'sound' (allowed: name, texture)");
}

TEST(JsonReader, DocumentChecksTheFormat) {
  const std::vector<std::string> keys = {"format", "a"};
  JsonReader none("t.json", RangeWording::kMustBe), old("t.json", RangeWording::kMustBe),
      array("t.json", RangeWording::kMustBe), good("t.json", RangeWording::kMustBe);
  EXPECT_FALSE(none.document(doc("{}"), "a thing", "thing 1", keys));
  EXPECT_EQ(none.error().message, "t.json: format: missing: a thing starts with \"format\": \"thing 1\"");
  EXPECT_FALSE(old.document(doc(R"({"format": "thing 0"})"), "a thing", "thing 1", keys));
  EXPECT_EQ(old.error().message, "t.json: format: \"thing 0\" is not a format this urushi reads (\"thing 1\")");
  EXPECT_FALSE(array.document(doc("[1]"), "a thing", "thing 1", keys));
  EXPECT_EQ(array.error().message, "t.json: a thing is a JSON object {...}, not an array [1]");
  EXPECT_TRUE(good.document(doc(R"({"format": "thing 1", "a": 2})"), "a thing", "thing 1", keys));
}

TEST(JsonReader, NumbersColoursAndChoices) {
  const Json d = doc(R"({"p": [1, 2], "c": "#ff0000", "l": [0.5, 0.25, 0.125], "k": "reinhart",
                         "i": 18446744073709551615, "s": [0, 0.5, 2]})");
  JsonReader r("t.json", RangeWording::kMustBe);
  glm::vec3 p(0), c(0), l(0), s(7);
  r.numbers(&d, "", "p", Range{0, 10}, p, "[x, y, z]");
  EXPECT_EQ(r.error().message, "t.json: p: expected 3 numbers [x, y, z], got an array [1,2]");
  JsonReader ok("t.json", RangeWording::kMustBe);
  ok.colour(&d, "", "c", c);
  ok.colour(&d, "", "l", l);
  EXPECT_FALSE(ok.failed());
  EXPECT_EQ(c, glm::vec3(1, 0, 0));
  EXPECT_EQ(l, glm::vec3(0.5f, 0.25f, 0.125f));
  ok.colour(&d, "", "s", s);
  EXPECT_EQ(ok.error().message, "t.json: s[2]: must be in [0, 1], got 2");
  EXPECT_EQ(s, glm::vec3(7));  // stored only when every number is right
  JsonReader choice("t.json", RangeWording::kMustBe);
  int k = 0;
  choice.choice(&d, "", "k", {"aces", "reinhard", "none"}, k);
  EXPECT_EQ(choice.error().message,
            "t.json: k: 'reinhart' is not one of aces, reinhard, none (did you mean 'reinhard'?)");
  JsonReader integer("t.json", RangeWording::kOutOfRange);
  int i = 0;
  integer.integer(&d, "", "i", 1, 16384, i);
  EXPECT_EQ(integer.error().message, "t.json: i: 18446744073709551615 is out of range [1, 16384]");
}

TEST(JsonReader, FilesResolveAgainstTheDocumentsFolder) {
  const fs::path dir = fs::path(URUSHI_TEST_OUTPUT) / "json" / "files";
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "mesh.obj") << "";
  const Json d = doc(R"({"a": "mesh.obj", "b": "nothing.obj", "c": "sub", "d": ""})");
  JsonReader r(dir / "t.json", RangeWording::kMustBe);
  fs::path a;
  r.file(&d, "", "a", "an OBJ", a);
  EXPECT_EQ(a, dir / "mesh.obj");
  for (const char* key : {"b", "c", "d"}) {
    JsonReader bad(dir / "t.json", RangeWording::kMustBe);
    fs::path out;
    bad.file(&d, "", key, "an OBJ", out);
    EXPECT_TRUE(bad.failed());
    EXPECT_TRUE(out.empty());
  }
  JsonReader missing(dir / "t.json", RangeWording::kMustBe);
  fs::path out;
  missing.file(&d, "", "b", "an OBJ", out);
  EXPECT_EQ(missing.error().message, (dir / "t.json").string() + ": b: no such file 'nothing.obj' (looked for " +
                                         (dir / "nothing.obj").string() + ")");
}

}  // namespace
}  // namespace urushi
