#include "kiosk/urushi/brdf_command.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "core/base/atomic_file.h"
#include "core/brdf/brdf_source.h"
#include "core/brdf/comparison_tables.h"
#include "core/brdf/specular_frame_table.h"
#include "core/brdf/table_error.h"
#include "core/brdf/table_file.h"
#include "core/image/plot.h"
#include "core/image/png.h"
#include "kiosk/common/args.h"

namespace urushi::cli {
namespace {

constexpr const char* kBrdfUsage =
    "usage: urushi brdf tabulate --brdf SPEC --budget N --out FILE\n"
    "       urushi brdf report --brdf SPEC [--budgets N,N,...] [--csv FILE] [--plot FILE.png]\n"
    "\n"
    "The paper's BRDF table (section 3.1): f(psi_i; theta, phi) in a spherical frame whose pole is the "
    "specular\n"
    "direction, graded towards the pole. SPEC is a preset name (gold-metallic-paint, ...), a table file or "
    "a\n"
    "MERL file. docs/brdf.md describes the table, its file format and its accuracy.\n"
    "\n"
    "tabulate  chooses the grid (N_psi x N_theta x N_phi, grading) of at most N entries (default 500) with "
    "the\n"
    "          lowest error on the training directions, writes it to FILE and prints its validation error\n"
    "report    prints, per budget, the RMS and maximum relative error on the validation directions of the\n"
    "          specular-frame table, the uniform normal-frame grid f(theta_i, theta_o, dphi) and the\n"
    "          half/difference grid f(theta_h, theta_d, phi_d), uniform and with MERL's sqrt(theta_h)\n"
    "          (default budgets 100,200,500,1000,2000,5000)\n"
    "\n"
    "  --brdf SPEC                 the BRDF to tabulate\n"
    "  --budget N                  entries (RGB triples) the table may hold, 16 to 1000000\n"
    "  --budgets N,N,...           budgets of the report (16 to 1000000 each)\n"
    "  --tables K,K,...            which tables to report: specular-frame, normal-frame, half-diff,\n"
    "                              half-diff-sqrt (default all)\n"
    "  --out FILE                  the table file to write\n"
    "  --csv FILE                  also write the report as CSV\n"
    "  --plot FILE.png             also plot error against table size, log-log\n"
    "  --interpolation cubic|multilinear   (default cubic)\n"
    "  --values log|linear         interpolate log f or f (default log)\n";

Result<TableOptions> read_options(const Args& args) {
  TableOptions o;
  if (auto v = args.text("interpolation")) {
    if (*v == "cubic") {
      o.interpolation = Interpolation::kCubic;
    } else if (*v == "multilinear") {
      o.interpolation = Interpolation::kMultilinear;
    } else {
      return args.error("interpolation", "expects cubic or multilinear, got '" + *v + "'");
    }
  }
  if (auto v = args.text("values")) {
    if (*v == "log") {
      o.values = ValueSpace::kLog;
    } else if (*v == "linear") {
      o.values = ValueSpace::kLinear;
    } else {
      return args.error("values", "expects log or linear, got '" + *v + "'");
    }
  }
  return o;
}

Result<std::vector<int>> read_budgets(const Args& args) {
  const std::string text = args.text("budgets").value_or("100,200,500,1000,2000,5000");
  std::vector<int> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    int v = 0;
    auto [ptr, ec] = std::from_chars(text.data() + start, text.data() + comma, v);
    if (comma == start || ec != std::errc() || ptr != text.data() + comma || v < 16 || v > 1000000)
      return args.error("budgets", "expects whole numbers from 16 to 1000000 separated by commas, got '" + text + "'");
    out.push_back(v);
    start = comma + 1;
  }
  return out;
}

constexpr const char* kTableKinds[] = {"specular-frame", "normal-frame", "half-diff", "half-diff-sqrt"};

Result<std::vector<std::string>> read_tables(const Args& args) {
  std::vector<std::string> out;
  const auto text = args.text("tables");
  if (!text) return std::vector<std::string>(std::begin(kTableKinds), std::end(kTableKinds));
  std::size_t start = 0;
  while (start <= text->size()) {
    std::size_t comma = text->find(',', start);
    if (comma == std::string::npos) comma = text->size();
    const std::string kind = text->substr(start, comma - start);
    if (std::find(std::begin(kTableKinds), std::end(kTableKinds), kind) == std::end(kTableKinds))
      return args.error("tables",
                        "expects names from specular-frame,normal-frame,half-diff,half-diff-sqrt, got '" + *text + "'");
    out.push_back(kind);
    start = comma + 1;
  }
  return out;
}

// An output's folder must exist before minutes of tabulation, not after.
Status check_output(const std::string& command, const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    return Error{command + ": " + path + ": folder " + parent.string() + " does not exist"};
  return {};
}

std::string percent(double e) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f%%", 100.0 * e);
  return buffer;
}

std::string grid_text(int a, int b, int c) {
  return std::to_string(a) + "x" + std::to_string(b) + "x" + std::to_string(c);
}

int run_tabulate(const std::vector<std::string>& argv) {
  const std::string command = "urushi brdf tabulate";
  auto args = Args::parse(command, argv, {"brdf", "budget", "out", "interpolation", "values"}, {});
  if (!args) return fail(args.error());
  auto spec = args->text("brdf");
  auto out = args->text("out");
  if (!spec) return fail(Error{command + ": --brdf SPEC is required"});
  if (!out) return fail(Error{command + ": --out FILE is required"});
  auto budget = args->integer("budget", 500, 16, 1000000);
  if (!budget) return fail(budget.error());
  auto options = read_options(*args);
  if (!options) return fail(options.error());
  if (Status s = check_output(command, *out); !s) return fail(s.error());
  auto source = load_brdf(*spec);
  if (!source) return fail(source.error());

  auto table = tabulate(**source, *budget, *options);
  if (!table) return fail(table.error());
  if (Status s = write_table(*out, *table); !s) return fail(s.error());
  const SpecularFrameLayout& l = table->layout();
  const TableError e = validation_error(*table, **source);
  std::fprintf(stderr,
               "%s: wrote %s (%s = %d entries, theta_max %.4g, grading %.3g; validation error rms %s, max %s)\n",
               command.c_str(), out->c_str(), grid_text(l.n_psi, l.n_theta, l.n_phi).c_str(), l.entries(), l.theta_max,
               l.theta_grading, percent(e.rms).c_str(), percent(e.max).c_str());
  return 0;
}

struct ReportRow {
  int budget;
  std::string table;
  int entries;
  std::string grid;
  TableError error;
};

// RMS (with markers) and maximum (thin, no markers) relative error against the entries each table holds,
// log-log, one colour per kind of table.
PlotSpec error_plot(const std::string& brdf, const std::vector<ReportRow>& rows) {
  PlotSpec spec;
  spec.title = "Table accuracy: " + brdf;
  spec.x_label = "table entries (RGB)";
  spec.y_label = "relative error (marked: RMS; plain: max)";
  spec.log_x = spec.log_y = true;
  std::vector<std::string> kinds;
  for (const ReportRow& r : rows)
    if (std::find(kinds.begin(), kinds.end(), r.table) == kinds.end()) kinds.push_back(r.table);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      PlotSeries series;
      series.label = kinds[k] + (pass == 0 ? " rms" : " max");
      series.colour = plot_colour(static_cast<int>(k));
      series.markers = pass == 0;
      for (const ReportRow& r : rows) {
        if (r.table == kinds[k]) series.points.emplace_back(r.entries, pass == 0 ? r.error.rms : r.error.max);
      }
      spec.series.push_back(std::move(series));
    }
  }
  spec.hlines.push_back({0.01, "1%"});
  return spec;
}

int run_report(const std::vector<std::string>& argv) {
  const std::string command = "urushi brdf report";
  auto args = Args::parse(command, argv, {"brdf", "budgets", "tables", "csv", "plot", "interpolation", "values"}, {});
  if (!args) return fail(args.error());
  auto spec = args->text("brdf");
  if (!spec) return fail(Error{command + ": --brdf SPEC is required"});
  auto budgets = read_budgets(*args);
  if (!budgets) return fail(budgets.error());
  auto options = read_options(*args);
  if (!options) return fail(options.error());
  auto tables = read_tables(*args);
  if (!tables) return fail(tables.error());
  const auto csv = args->text("csv");
  const auto plot = args->text("plot");
  for (const auto& path : {csv, plot}) {
    if (!path) continue;
    if (Status s = check_output(command, *path); !s) return fail(s.error());
  }
  auto source = load_brdf(*spec);
  if (!source) return fail(source.error());

  const DirectionSet validation = validation_directions();
  const ErrorReference reference = make_reference(**source, validation);
  std::printf("%s: relative error on the validation directions (%d incidences x %d), floor %.0f%% of the peak\n",
              (*source)->name().c_str(), kIncidences, kValidationPairsPerIncidence, 100.0 * kErrorFloor);
  std::printf("%-8s %-16s %8s %-12s %10s %10s\n", "budget", "table", "entries", "grid", "rms", "max");
  std::vector<ReportRow> rows;
  auto add = [&](int budget, const char* kind, int entries, std::string grid, const Brdf& table) {
    rows.push_back({budget, kind, entries, std::move(grid), measure_error(table, reference)});
    const ReportRow& r = rows.back();
    std::printf("%-8d %-16s %8d %-12s %10s %10s\n", r.budget, r.table.c_str(), r.entries, r.grid.c_str(),
                percent(r.error.rms).c_str(), percent(r.error.max).c_str());
    std::fflush(stdout);
  };
  auto wanted = [&](const char* kind) { return std::find(tables->begin(), tables->end(), kind) != tables->end(); };
  for (int budget : *budgets) {
    if (wanted("specular-frame")) {
      auto s = tabulate(**source, budget, *options);
      if (!s) return fail(s.error());
      const SpecularFrameLayout& l = s->layout();
      add(budget, "specular-frame", l.entries(), grid_text(l.n_psi, l.n_theta, l.n_phi), *s);
    }
    if (wanted("normal-frame")) {
      auto n = tabulate_normal_frame(**source, budget, *options);
      if (!n) return fail(n.error());
      const NormalFrameLayout& l = n->layout();
      add(budget, "normal-frame", l.entries(), grid_text(l.n_theta_i, l.n_theta_o, l.n_phi), *n);
    }
    for (float grading : {1.0f, 2.0f}) {
      const char* kind = grading == 1.0f ? "half-diff" : "half-diff-sqrt";
      if (!wanted(kind)) continue;
      auto h = tabulate_half_difference(**source, budget, grading, *options);
      if (!h) return fail(h.error());
      const HalfDifferenceLayout& l = h->layout();
      add(budget, kind, l.entries(), grid_text(l.n_theta_h, l.n_theta_d, l.n_phi_d), *h);
    }
  }

  // Both outputs are made before either is written, so that a failure leaves neither.
  ImageRgba8 picture;
  if (plot) picture = plot_lines(error_plot((*source)->name(), rows), 1200, 800);
  AtomicFileSet files;
  if (csv) {
    std::string text = "brdf,budget,table,entries,grid,rms,max\n";
    const std::string brdf = (*source)->name();
    for (const ReportRow& r : rows) {
      char line[512];
      std::snprintf(line, sizeof line, "\"%s\",%d,%s,%d,%s,%.6g,%.6g\n", brdf.c_str(), r.budget, r.table.c_str(),
                    r.entries, r.grid.c_str(), r.error.rms, r.error.max);
      text += line;
    }
    const auto bytes = std::as_bytes(std::span(text.data(), text.size()));
    if (Status s = files.write(*csv, [&](const std::filesystem::path& at) { return write_file_atomically(at, bytes); });
        !s)
      return fail(s.error());
  }
  if (plot)
    if (Status s = files.write(*plot, [&](const std::filesystem::path& at) { return write_png(at, picture); }); !s)
      return fail(s.error());
  if (Status s = files.commit(); !s) return fail(s.error());
  return 0;
}

}  // namespace

int run_brdf(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    std::fputs(kBrdfUsage, argv.empty() ? stderr : stdout);
    return argv.empty() ? 2 : 0;
  }
  const std::string sub = argv[0];
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  for (const auto& a : rest) {
    if (a == "--help") {
      std::fputs(kBrdfUsage, stdout);
      return 0;
    }
  }
  if (sub == "tabulate") return run_tabulate(rest);
  if (sub == "report") return run_report(rest);
  std::fprintf(stderr, "urushi brdf: unknown subcommand '%s' (tabulate or report)\n", sub.c_str());
  return 2;
}

}  // namespace urushi::cli
