// make_makie_fixtures: writes the synthetic makie item's exposure bracket, its colour samples and the ground
// truth (see makie_fixtures.h) into a folder. Deterministic: the same options give byte-identical files.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tools/synth/makie_fixtures.h"

namespace {

constexpr const char* kUsage =
    "usage: make_makie_fixtures [options]\n"
    "\n"
    "Writes a synthetic makie item photographed by a simulated camera: bracket.json + shot_k.png (the item),\n"
    "samples/<colour>/ (one bracket per urushi colour and one of the gold), truth.json, truth_response.txt,\n"
    "truth_radiance.exr, truth_p.exr, truth_q.exr.\n"
    "\n"
    "  --out DIR          folder to write (default fixtures/makie)\n"
    "  --size WxH         item picture size (default 320x240)\n"
    "  --shots N          exposures one stop apart, 2..16 (default 9)\n"
    "  --shortest S       shortest exposure in seconds (default 0.001953125 = 1/512)\n"
    "  --bits 8|16        PNG bit depth of the shots (default 8)\n"
    "  --sample-size N    side of each colour sample in pixels (default 48)\n"
    "  --seed N           noise and sprinkle seed (default 1)\n"
    "  --threads N        threads, 0 = one per core (default 0); the files do not depend on it\n";

int fail(const std::string& message) {
  std::fprintf(stderr, "make_makie_fixtures: %s\n", message.c_str());
  return 1;
}

bool parse_long(const std::string& text, long long min, long long max, long long& out) {
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < min || value > max) return false;
  out = value;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  urushi::synth::MakieFixtureOptions options;
  std::string out = "fixtures/makie";
  const std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& name = args[i];
    if (name == "--help" || name == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= args.size()) return fail(name + ": unknown option or missing value (see --help)");
    const std::string& value = args[++i];
    long long n = 0;
    if (name == "--out") {
      out = value;
    } else if (name == "--size") {
      const auto x = value.find('x');
      long long w = 0, h = 0;
      if (x == std::string::npos || !parse_long(value.substr(0, x), 16, 8192, w) ||
          !parse_long(value.substr(x + 1), 16, 8192, h))
        return fail("--size: expected WxH with sides 16..8192, got '" + value + "'");
      options.width = static_cast<int>(w);
      options.height = static_cast<int>(h);
    } else if (name == "--shots") {
      if (!parse_long(value, 2, 16, n)) return fail("--shots: expected 2..16, got '" + value + "'");
      options.shots = static_cast<int>(n);
    } else if (name == "--shortest") {
      char* end = nullptr;
      const double s = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !(s > 0 && s < 10))
        return fail("--shortest: expected seconds in (0, 10), got '" + value + "'");
      options.shortest_s = s;
    } else if (name == "--bits") {
      if (value != "8" && value != "16") return fail("--bits: expected 8 or 16, got '" + value + "'");
      options.sixteen_bit = value == "16";
    } else if (name == "--sample-size") {
      if (!parse_long(value, 8, 1024, n)) return fail("--sample-size: expected 8..1024, got '" + value + "'");
      options.sample_size = static_cast<int>(n);
    } else if (name == "--seed") {
      if (!parse_long(value, 0, 1LL << 62, n)) return fail("--seed: expected a non-negative integer");
      options.seed = static_cast<std::uint64_t>(n);
      options.design.seed = options.seed;
    } else if (name == "--threads") {
      if (!parse_long(value, 0, 256, n)) return fail("--threads: expected 0..256, got '" + value + "'");
      options.threads = static_cast<unsigned>(n);
    } else {
      return fail(name + ": unknown option (see --help)");
    }
  }
  if (urushi::Status s = urushi::synth::write_makie_fixtures(out, options); !s) return fail(s.error().message);
  return 0;
}
