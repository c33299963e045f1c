// The exhibit's "quality" object (issue 21): every key good and bad. Each bad value gives one line that names
// the file, the key and the allowed values.
#include <gtest/gtest.h>

#include <string>

#include "core/exhibit/parse.h"

namespace urushi {
namespace {

std::string with_quality(const std::string& quality) {
  return R"({"format": "urushi-exhibit 1", "title": "t", "pieces": [{"shape": "bowl"}], "quality": )" + quality + "}";
}

TEST(Quality, DefaultsAreTheHighLevelsShadows) {
  auto e = parse_exhibit(with_quality("{}"), "q.json");
  ASSERT_TRUE(e.ok()) << e.error().message;
  EXPECT_TRUE(e->quality.shadows);
  EXPECT_EQ(e->quality.shadow_map_size, 512);
  EXPECT_TRUE(e->quality.shadow_every_light) << "every light's mask unless shadow_lights says key";
}

TEST(Quality, ShadowLightsIsReadAndWrittenBack) {
  for (const auto& [text, every] : {std::pair{"key", false}, std::pair{"every", true}}) {
    auto e = parse_exhibit(with_quality(std::string(R"({"shadow_lights": ")") + text + R"("})"), "q.json");
    ASSERT_TRUE(e.ok()) << e.error().message;
    EXPECT_EQ(e->quality.shadow_every_light, every) << text;
    auto back = parse_exhibit(exhibit_to_json(*e, "."), "q.json");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->quality, e->quality);
  }
}

TEST(Quality, ShadowKeysAreReadAndWrittenBack) {
  auto e = parse_exhibit(with_quality(R"({"shadows": true, "shadow_map_size": 2048})"), "q.json");
  ASSERT_TRUE(e.ok()) << e.error().message;
  EXPECT_TRUE(e->quality.shadows);
  EXPECT_EQ(e->quality.shadow_map_size, 2048);
  auto back = parse_exhibit(exhibit_to_json(*e, "."), "q.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->quality, e->quality);
}

TEST(Quality, BadShadowSettingsNameTheKeyAndTheAllowedValues) {
  struct Case {
    const char* quality;
    const char* key;
    const char* words;
  };
  for (const Case& c : {Case{R"({"shadow_map_size": 1000})", "quality.shadow_map_size", "512, 1024, 2048 or 4096"},
                        Case{R"({"shadow_map_size": 1024.5})", "quality.shadow_map_size", "512, 1024, 2048 or 4096"},
                        Case{R"({"shadow_map_size": "big"})", "quality.shadow_map_size", "512, 1024, 2048 or 4096"},
                        Case{R"({"shadows": "yes"})", "quality.shadows", "true or false"},
                        Case{R"({"shadow_lights": "all"})", "quality.shadow_lights", "key"},
                        Case{R"({"shadow_lights": "all"})", "quality.shadow_lights", "every"},
                        Case{R"({"shadow_lights": 4})", "quality.shadow_lights", "every"},
                        Case{R"({"shadow": true})", "quality", "shadows"}}) {
    auto e = parse_exhibit(with_quality(c.quality), "q.json");
    ASSERT_FALSE(e.ok()) << c.quality;
    const std::string& m = e.error().message;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind("q.json", 0), 0u) << m;
    EXPECT_NE(m.find(c.key), std::string::npos) << m;
    EXPECT_NE(m.find(c.words), std::string::npos) << m;
  }
}

TEST(Quality, ReflectionsAreOnAtMediumAndHighAndOffAtLow) {
  for (const auto& [level, on] : {std::pair{"low", false}, std::pair{"medium", true}, std::pair{"high", true}}) {
    auto e = parse_exhibit(with_quality(std::string(R"({"level": ")") + level + R"("})"), "q.json");
    ASSERT_TRUE(e.ok()) << e.error().message;
    EXPECT_EQ(e->quality.reflections, on) << level;
  }
  for (const auto& [text, on] : {std::pair{"false", false}, std::pair{"true", true}}) {
    auto e = parse_exhibit(with_quality(std::string(R"({"level": "low", "reflections": )") + text + "}"), "q.json");
    ASSERT_TRUE(e.ok()) << e.error().message;
    EXPECT_EQ(e->quality.reflections, on) << text;
    auto back = parse_exhibit(exhibit_to_json(*e, "."), "q.json");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->quality, e->quality);
  }
}

TEST(Quality, BadReflectionsNameTheKeyAndTheAllowedValues) {
  for (const char* bad : {R"({"reflections": "on"})", R"({"reflections": 1})", R"({"reflections": null})"}) {
    auto e = parse_exhibit(with_quality(bad), "q.json");
    ASSERT_FALSE(e.ok()) << bad;
    const std::string& m = e.error().message;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind("q.json: quality.reflections", 0), 0u) << m;
    EXPECT_NE(m.find("true or false"), std::string::npos) << m;
  }
  auto typo = parse_exhibit(with_quality(R"({"reflection": true})"), "q.json");
  ASSERT_FALSE(typo.ok());
  EXPECT_NE(typo.error().message.find("reflections"), std::string::npos) << typo.error().message;
}

}  // namespace
}  // namespace urushi
