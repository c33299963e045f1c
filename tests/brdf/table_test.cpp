// The specular-frame table of the paper (§3.1) and its two foils: values at the nodes, the symmetry that lets
// φ be folded, accuracy against budget, the paper's claim on a sharp lobe, the file format, and safety
// everywhere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "core/brdf/comparison_tables.h"
#include "core/brdf/models.h"
#include "core/brdf/presets.h"
#include "core/brdf/specular_frame_table.h"
#include "core/brdf/table_error.h"
#include "core/brdf/table_file.h"

namespace urushi {
namespace {

namespace fs = std::filesystem;
constexpr float kPi = std::numbers::pi_v<float>;

BrdfPtr preset(const std::string& name) {
  auto p = make_preset(name);
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message);
  return *p;
}

fs::path output_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::path(URUSHI_TEST_OUTPUT) / "brdf_table" / info->name();
  fs::create_directories(d);
  return d;
}

glm::vec3 direction(float theta, float phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

bool close(const Rgb& a, const Rgb& b, float relative) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(a[c] - b[c]) > relative * std::max(std::abs(b[c]), 1e-6f)) return false;
  return true;
}

const TableOptions kAllOptions[] = {
    {Interpolation::kCubic, ValueSpace::kLog},
    {Interpolation::kCubic, ValueSpace::kLinear},
    {Interpolation::kMultilinear, ValueSpace::kLog},
    {Interpolation::kMultilinear, ValueSpace::kLinear},
};

TEST(SpecularFrame, CoordinatesRoundTrip) {
  for (float psi : {0.0f, 0.3f, 1.0f, 1.5f}) {
    for (float theta : {0.01f, 0.2f, 0.9f, 1.6f}) {
      for (float phi : {0.0f, 0.7f, 2.0f, kPi}) {
        const DirectionPair p = specular_frame_directions(psi, theta, phi);
        if (p.wo.z <= 0.0f) continue;
        const SpecularFrameCoordinates c = specular_frame_coordinates(p.wi, p.wo);
        EXPECT_NEAR(c.psi, psi, 1e-5f);
        EXPECT_NEAR(c.theta, theta, 1e-5f);
        if (psi > 0.0f) {
          EXPECT_NEAR(c.phi, phi, 1e-4f) << psi << " " << theta;
        }
      }
    }
  }
  // φ = 0 leans towards the normal: with ωi in the xz-plane, ωo at φ = 0 is higher than at φ = π.
  EXPECT_GT(specular_frame_directions(0.8f, 0.3f, 0.0f).wo.z, specular_frame_directions(0.8f, 0.3f, kPi).wo.z);
  // The pole is the mirror direction.
  const glm::vec3 wi = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
  EXPECT_NEAR(specular_frame_coordinates(wi, mirror(wi)).theta, 0.0f, 1e-6f);
}

TEST(SpecularFrame, TableEqualsSourceAtNodes) {
  const BrdfPtr source = preset("gold-metallic-paint3");
  for (const TableOptions& options : kAllOptions) {
    for (bool centred : {true, false}) {
      const SpecularFrameTable table = SpecularFrameTable::build(*source, {6, 14, 5, kPi, 2.5f, centred, options});
      int checked = 0;
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 14; ++j) {
          for (int k = 0; k < 5; ++k) {
            const DirectionPair p = table.node_directions(i, j, k);
            // Every entry, lifted or not, is the source at the directions the node stands for.
            ASSERT_TRUE(close(table.entry(i, j, k), source->eval(p.wi, p.wo), 1e-6f));
            // Where the node is its own direction, the table reproduces its entry there.
            const SpecularFrameCoordinates c = table.node(i, j, k);
            const DirectionPair own = specular_frame_directions(c.psi, c.theta, c.phi);
            if (own.wo.z < kHorizonZ || own.wi.z < kHorizonZ) continue;
            EXPECT_TRUE(close(table.eval(p.wi, p.wo), table.entry(i, j, k), 2e-3f))
                << "node " << i << "," << j << "," << k << ": " << table.eval(p.wi, p.wo).r << " vs "
                << table.entry(i, j, k).r;
            ++checked;
          }
        }
      }
      EXPECT_GT(checked, 200);
    }
  }
}

TEST(SpecularFrame, NodesBelowTheHorizonHoldTheValueJustAboveIt) {
  const BrdfPtr source = preset("gold-metallic-paint");
  const SpecularFrameTable table = SpecularFrameTable::build(*source, {5, 10, 5, kPi, 1.0f, false, {}});
  int below = 0, along_psi = 0;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 10; ++j) {
      for (int k = 0; k < 5; ++k) {
        const SpecularFrameCoordinates c = table.node(i, j, k);
        if (specular_frame_directions(c.psi, c.theta, c.phi).wo.z >= kHorizonZ) continue;
        ++below;
        const DirectionPair p = table.node_directions(i, j, k);
        EXPECT_GE(p.wo.z, kHorizonZ * 0.999f);
        EXPECT_LE(p.wo.z, kHorizonZ + 1e-4f);
        const Rgb e = table.entry(i, j, k);
        EXPECT_GT(e.r, 0.0f) << "a zero node would drag the cells at the horizon down";
        EXPECT_TRUE(close(e, source->eval(p.wi, p.wo), 1e-6f));
        // Where some lower incidence shows the node's (θ, φ), the node holds the value there.
        const SpecularFrameCoordinates held = specular_frame_coordinates(p.wi, p.wo);
        if (c.theta <= kPi / 2 && c.psi > 0.0f) {
          EXPECT_LT(held.psi, c.psi);
          EXPECT_NEAR(held.theta, c.theta, 1e-4f);
          if (c.theta > 0.01f) {
            EXPECT_NEAR(held.phi, c.phi, 1e-3f);
          }
          ++along_psi;
        }
      }
    }
  }
  EXPECT_GT(below, 20);
  EXPECT_GT(along_psi, 5);
}

// An isotropic BRDF is symmetric about the plane of incidence (φ ↔ −φ, what lets the tables fold the azimuth)
// and invariant under turns about the normal; every table must be too.
TEST(Tables, SymmetricAboutThePlaneOfIncidenceAndIsotropic) {
  const BrdfPtr source = preset("gold-metallic-paint");
  const SpecularFrameTable s = SpecularFrameTable::build(*source, {6, 12, 6, kPi, 2.0f, true, {}});
  const NormalFrameGrid n = NormalFrameGrid::build(*source, {8, 8, 8, true, {}});
  const HalfDifferenceGrid h = HalfDifferenceGrid::build(*source, {8, 8, 8, 2.0f, true, {}});
  const Brdf* brdfs[] = {source.get(), &s, &n, &h};
  int compared = 0;
  for (float ti : {0.1f, 0.6f, 1.2f, 1.5f}) {
    for (float pi : {0.0f, 1.0f, 4.0f}) {
      const glm::vec3 wi = direction(ti, pi);
      const glm::vec3 b = glm::normalize(glm::vec3(-wi.y, wi.x, 0.0f));  // normal of the plane of incidence
      for (float to : {0.05f, 0.5f, 1.0f, 1.45f}) {
        for (float po : {0.3f, 1.7f, 2.9f, 5.0f}) {
          const glm::vec3 wo = direction(to, po);
          const glm::vec3 reflected = wo - 2.0f * glm::dot(wo, b) * b;
          const float turn = 0.77f;
          auto rotate = [&](const glm::vec3& w) {
            return glm::vec3(std::cos(turn) * w.x - std::sin(turn) * w.y, std::sin(turn) * w.x + std::cos(turn) * w.y,
                             w.z);
          };
          for (const Brdf* brdf : brdfs) {
            const Rgb f = brdf->eval(wi, wo);
            EXPECT_TRUE(close(brdf->eval(wi, reflected), f, 1e-3f)) << brdf->name();
            EXPECT_TRUE(close(brdf->eval(rotate(wi), rotate(wo)), f, 1e-3f)) << brdf->name();
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 4 * 3 * 4 * 4 * 4);
}

TEST(TableError, SetsAreFixedAndDisjoint) {
  const DirectionSet a = validation_directions(), b = validation_directions(), t = training_directions();
  ASSERT_EQ(a.pairs.size(), static_cast<std::size_t>(kIncidences * kValidationPairsPerIncidence));
  ASSERT_EQ(t.pairs.size(), static_cast<std::size_t>(kIncidences * kTrainingPairsPerIncidence));
  EXPECT_EQ(std::memcmp(a.pairs.data(), b.pairs.data(), a.pairs.size() * sizeof(DirectionPair)), 0);
  for (float va : a.incidences)
    for (float ta : t.incidences) EXPECT_GT(std::abs(va - ta), 0.07f);  // 4.5° apart
  for (const DirectionPair& p : a.pairs) {
    ASSERT_GT(p.wo.z, 0.0f);
    ASSERT_NEAR(glm::length(p.wo), 1.0f, 1e-5f);
  }
  // The source against itself has no error; a table that is 10 % high everywhere has 10 % error at the peak.
  const BrdfPtr source = preset("silver-metallic-paint");
  EXPECT_EQ(validation_error(*source, *source).max, 0.0);
  struct Scaled final : Brdf {
    const Brdf* b;
    Rgb eval(const glm::vec3& wi, const glm::vec3& wo) const override { return 1.1f * b->eval(wi, wo); }
    std::string name() const override { return "scaled"; }
  } scaled;
  scaled.b = source.get();
  EXPECT_NEAR(validation_error(scaled, *source).max, 0.1, 1e-4);
}

TEST(Tables, ErrorFallsWithBudget) {
  const BrdfPtr source = preset("gold-metallic-paint");
  double last_spec = 1e9, last_normal = 1e9;
  for (int budget : {100, 400, 1600}) {
    auto s = tabulate(*source, budget);
    auto n = tabulate_normal_frame(*source, budget);
    ASSERT_TRUE(s.ok() && n.ok());
    EXPECT_LE(s->layout().entries(), budget);
    EXPECT_LE(n->layout().entries(), budget);
    const double es = validation_error(*s, *source).rms, en = validation_error(*n, *source).rms;
    EXPECT_LT(es, last_spec) << budget;
    EXPECT_LT(en, last_normal) << budget;
    last_spec = es;
    last_normal = en;
  }
  EXPECT_LT(last_spec, 0.02);
}

// The paper's claim (§3.1): several hundred entries in the specular frame against ~100 000 on a uniform grid.
// On the stress case (a lobe ~2° wide) at 500 entries we measured, RMS / max relative error on the validation
// directions: specular-frame table 0.40 % / 4.6 %, normal-frame grid 58 % / 100 % (no node falls within the
// lobe at most incidences, so the best grid it can choose leaves the peak out), half-difference grid with
// MERL's √θh 15 % / 350 % (docs/brdf.md).
TEST(Tables, SpecularFrameBeatsTheUniformGridOnASharpLobe) {
  const BrdfPtr source = preset("gold-metallic-paint2");
  auto s = tabulate(*source, 500);
  auto n = tabulate_normal_frame(*source, 500);
  auto h = tabulate_half_difference(*source, 500, 2.0f);
  ASSERT_TRUE(s.ok() && n.ok() && h.ok());
  const TableError es = validation_error(*s, *source), en = validation_error(*n, *source),
                   eh = validation_error(*h, *source);
  EXPECT_LT(es.rms, 0.01);
  EXPECT_LT(es.max, 0.1);
  EXPECT_GT(en.rms, 50.0 * es.rms);
  EXPECT_GT(eh.rms, 10.0 * es.rms);
}

TEST(Tables, BadBudgetIsAnError) {
  const BrdfPtr source = preset("gold-metallic-paint");
  auto t = tabulate(*source, 3);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("budget 3"), std::string::npos);
  EXPECT_FALSE(tabulate_normal_frame(*source, 0).ok());
}

TEST(TableFile, RoundTripIsBitExact) {
  const BrdfPtr source = preset("gold-metallic-paint2");
  for (const TableOptions& options : kAllOptions) {
    const SpecularFrameTable table =
        SpecularFrameTable::build(*source, {5, 17, 3, 2.0f, 2.5f, options.values == ValueSpace::kLog, options});
    const fs::path path = output_dir() / "table.txt";
    ASSERT_TRUE(write_table(path, table).ok());
    auto read = read_table(path);
    ASSERT_TRUE(read.ok()) << read.error().message;
    const SpecularFrameLayout& a = table.layout();
    const SpecularFrameLayout& b = read->layout();
    EXPECT_EQ(a.n_psi, b.n_psi);
    EXPECT_EQ(a.n_theta, b.n_theta);
    EXPECT_EQ(a.n_phi, b.n_phi);
    EXPECT_EQ(std::memcmp(&a.theta_max, &b.theta_max, sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(&a.theta_grading, &b.theta_grading, sizeof(float)), 0);
    EXPECT_EQ(a.psi_centred, b.psi_centred);
    EXPECT_EQ(a.options.interpolation, b.options.interpolation);
    EXPECT_EQ(a.options.values, b.options.values);
    ASSERT_EQ(table.entries().size(), read->entries().size());
    EXPECT_EQ(std::memcmp(table.entries().data(), read->entries().data(), table.entries().size() * sizeof(Rgb)), 0);
    EXPECT_EQ(read->name(), table.name());
    const glm::vec3 wi = direction(0.7f, 0.2f), wo = direction(0.75f, 3.2f);
    const Rgb x = table.eval(wi, wo), y = read->eval(wi, wo);
    EXPECT_EQ(std::memcmp(&x, &y, sizeof(Rgb)), 0);
  }
}

// Each damaged file is refused with one line naming the file and the line.
TEST(TableFile, BadFilesGiveOneLineErrors) {
  const BrdfPtr source = preset("gold-metallic-paint");
  const SpecularFrameTable table = SpecularFrameTable::build(*source, {2, 3, 2, kPi, 2.0f, true, {}});
  const fs::path good = output_dir() / "good.txt";
  ASSERT_TRUE(write_table(good, table).ok());
  std::string text;
  {
    std::ifstream in(good, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_EQ(text.rfind("urushi-specular-frame-table 1\n", 0), 0u);
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  const std::size_t first_entry = text.find("entries 12\n") + std::strlen("entries 12\n");
  const std::string first_entry_line = text.substr(first_entry, text.find('\n', first_entry) - first_entry);
  struct Case {
    const char* name;
    std::string content;
    const char* expect;  // in the message, after "path:line: "
  };
  const Case cases[] = {
      {"version", replace("urushi-specular-frame-table 1", "urushi-specular-frame-table 2"), ":1: table version 2"},
      {"nan", replace(first_entry_line, "nan 0.1 0.1"), ":9: entry 'nan' is not finite"},
      {"inf", replace(first_entry_line, "0.1 inf 0.1"), ":9: entry 'inf' is not finite"},
      {"negative", replace(first_entry_line, "0.1 0.1 -0.5"), ":9: entry '-0.5' is negative"},
      {"garbage", replace(first_entry_line, "0.1 x7 0.1"), ":9: entry 'x7' is not a number"},
      {"short-entry", replace(first_entry_line, "0.1 0.1"), ":9: expected an entry 'R G B'"},
      {"truncated", text.substr(0, first_entry + 3 * (first_entry_line.size() + 1)), "file ends after"},
      {"count", replace("entries 12", "entries 13"), ":8: entries 13, but the grid has 2x3x2 = 12"},
      {"grid", replace("phi 2", "phi 0"), ":5: phi count must be"},
      {"not-a-table", "P6\n1 1\n255\n...", ":1: not a specular-frame table"},
      {"empty", "", ":1: empty file"},
      {"after-end", text + "0.1 0.2 0.3\n", "unexpected text after 'end'"},
      {"no-end", replace("\nend\n", "\n"), "expected 'end' after 12 entries"},
  };
  for (const Case& c : cases) {
    const fs::path path = output_dir() / (std::string(c.name) + ".txt");
    {
      std::ofstream out(path, std::ios::binary);
      out << c.content;
    }
    auto r = read_table(path);
    ASSERT_FALSE(r.ok()) << c.name;
    const std::string& m = r.error().message;
    EXPECT_EQ(m.find('\n'), std::string::npos) << c.name << ": " << m;
    EXPECT_EQ(m.rfind(path.string() + ":", 0), 0u) << c.name << ": " << m;
    EXPECT_NE(m.find(c.expect), std::string::npos) << c.name << ": " << m;
  }
  auto missing = read_table(output_dir() / "missing.txt");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("missing.txt"), std::string::npos);
  EXPECT_TRUE(looks_like_table(std::as_bytes(std::span(text.data(), text.size()))));
}

TEST(TableFile, WriteIsAtomic) {
  const BrdfPtr source = preset("gold-metallic-paint");
  const SpecularFrameTable table = SpecularFrameTable::build(*source, {2, 3, 2, kPi, 2.0f, true, {}});
  const fs::path path = output_dir() / "no-such-folder" / "table.txt";
  EXPECT_FALSE(write_table(path, table).ok());
  EXPECT_FALSE(fs::exists(path));
}

// A dense sweep over both hemispheres, grazing angles and degenerate pairs included: never NaN, never
// negative, and zero below the horizon.
TEST(Tables, EvalIsFiniteAndNonNegativeEverywhere) {
  const BrdfPtr sources[] = {preset("gold-metallic-paint2"), preset("gold-metallic-paint-ct")};
  for (const BrdfPtr& source : sources) {
    std::vector<std::unique_ptr<Brdf>> tables;
    for (const TableOptions& o : kAllOptions) {
      for (bool centred : {true, false}) {
        tables.push_back(std::make_unique<SpecularFrameTable>(
            SpecularFrameTable::build(*source, {5, 20, 3, kPi, 3.0f, centred, o})));
        tables.push_back(std::make_unique<NormalFrameGrid>(NormalFrameGrid::build(*source, {6, 6, 5, centred, o})));
        tables.push_back(
            std::make_unique<HalfDifferenceGrid>(HalfDifferenceGrid::build(*source, {6, 6, 5, 2.0f, centred, o})));
      }
    }
    const float thetas[] = {0.0f, 1e-4f, 0.02f, 0.3f, 0.8f, 1.2f, 1.5f, 1.5697f, 1.5707f, kPi / 2, 1.6f, 2.5f, kPi};
    for (const auto& table : tables) {
      int nonzero = 0;
      for (float ti : thetas) {
        for (float pi : {0.0f, 2.1f}) {
          const glm::vec3 wi = direction(ti, pi);
          for (int k = 0; k < 40; ++k) {
            for (int l = 0; l < 24; ++l) {
              const float to = (k < 36 ? static_cast<float>(k) / 35.0f * (kPi / 2) : thetas[k - 36 + 6]);
              const glm::vec3 wo = direction(to, static_cast<float>(l) / 24.0f * 2.0f * kPi);
              for (const glm::vec3& w : {wo, mirror(wi), glm::vec3(0, 0, 1)}) {
                const Rgb f = table->eval(wi, w);
                for (int c = 0; c < 3; ++c) {
                  ASSERT_TRUE(std::isfinite(f[c]) && f[c] >= 0.0f)
                      << table->name() << " at θi " << ti << " θo " << to << ": " << f[c];
                }
                if (wi.z <= 0.0f || w.z <= 0.0f) {
                  ASSERT_EQ(f, Rgb(0.0f)) << table->name();
                }
                nonzero += f.r > 0.0f;
              }
            }
          }
        }
      }
      EXPECT_GT(nonzero, 10000) << table->name();
    }
  }
}

}  // namespace
}  // namespace urushi
