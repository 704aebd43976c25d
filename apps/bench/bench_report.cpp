#include "apps/bench/bench_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "apps/bench/bench_plot.h"
#include "apps/bench/bench_report_compare.h"
#include "apps/bench/bench_sheets.h"
#include "apps/bench/machine_load.h"
#include "apps/bench/report_html.h"
#include "core/error.h"

extern char** environ;  // the environment gnuplot inherits; POSIX has programs declare it

namespace lmm {

namespace fs = std::filesystem;

namespace {

// The RRTA row and the LMM rows of one configuration (same sweep, scene, resolution, shadows).
struct Pair {
  const BenchRow* rrta = nullptr;
  std::vector<const BenchRow*> lmm;
};

std::vector<Pair> pairs_of(const std::vector<BenchRow>& rows, const std::string& sweep) {
  std::vector<Pair> out;
  for (const BenchRow& r : rows) {
    if (r.sweep != sweep) continue;
    if (r.method == "rrta") {
      out.push_back({&r, {}});
    } else if (!out.empty() && out.back().rrta->scene == r.scene &&
               out.back().rrta->width == r.width && out.back().rrta->height == r.height) {
      out.back().lmm.push_back(&r);
    }
  }
  return out;
}

std::string seconds(double s) { return fmt::format("{:.3f}", s); }
std::string megabytes(uint64_t b) { return fmt::format("{:.0f}", double(b) / (1 << 20)); }
std::string psnr(double p) { return std::isfinite(p) ? fmt::format("{:.2f}", p) : "inf"; }

std::string image_line(const std::string& name, bool drawn) {
  return drawn ? "![" + name + "](plots/" + name + ".svg)\n\n" : "";
}

double speedup(const Pair& p) {
  return p.lmm.empty() || !(p.lmm.front()->total_s > 0) ? 0.0
                                                        : p.rrta->total_s / p.lmm.front()->total_s;
}

void lights_section(std::ostream& md, const std::vector<Pair>& pairs, const std::string& title,
                    const std::string& name, const ReportOptions& o, ReportResult& result) {
  if (pairs.empty()) return;
  md << "## " << title << "\n\n";
  md << "| lights | RRTA s | LMM s | speed-up | LMM preprocess s | LMM RMSE | PSNR dB | RRTA rays "
        "| "
        "LMM rays | peak RSS MB |\n|---|---|---|---|---|---|---|---|---|---|\n";
  Series rrta{"RRTA", {}}, lmm{"LMM", {}};
  for (const Pair& p : pairs) {
    if (p.lmm.empty()) continue;
    const BenchRow& l = *p.lmm.front();
    md << fmt::format("| {} | {} | {} | {:.2f} | {} | {:.4f} | {} | {} | {} | {} |\n",
                      p.rrta->lights, seconds(p.rrta->total_s), seconds(l.total_s), speedup(p),
                      seconds(l.preprocess_s), l.rmse, psnr(l.psnr_db), p.rrta->rays, l.rays,
                      megabytes(l.peak_rss_bytes));
    rrta.points.push_back({double(p.rrta->lights), p.rrta->total_s});
    lmm.points.push_back({double(l.lights), l.total_s});
  }
  md << "\n";
  md << image_line(name, plot(o, name, "point lights", "total time s (BVH + preprocess + render)",
                              true, true, {rrta, lmm}, "", result));
}

// What the single-configuration sweeps render, for the page's readers.
std::string single_description(const BenchRow& r) {
  if (r.sweep == "target")
    return "The far view: a field of about a thousand ~1k-triangle unit spheres seen "
           "from afar, about one lattice point per lit pixel (LMM's worst case)";
  if (r.sweep == "target_closeup")
    return "The close-up: 16 unit spheres of ~62k triangles each filling the frame, many "
           "pixels per lattice point";
  if (r.sweep == "target_large")
    return "The large field: ten thousand ~1k-triangle unit spheres seen from afar";
  if (r.scene == "wuson")
    return fmt::format(
        "A real model: Wuson from Debian's assimp-testmodels, {} triangles with "
        "the floor, in glass",
        r.triangles);
  return fmt::format("A real model: {}, {} triangles", r.scene, r.triangles);
}

void single_section(std::ostream& md, const std::vector<BenchRow>& rows) {
  std::ostringstream table;
  bool model = false, target = false;
  for (const char* sweep : {"model", "target", "target_closeup", "target_large"})
    for (const Pair& p : pairs_of(rows, sweep)) {
      if (p.lmm.empty()) continue;
      (p.rrta->sweep == "model" ? model : target) = true;
      const BenchRow& l = *p.lmm.front();
      table << fmt::format(
          "| {} | {} | {} | {}x{} | {} | {} | {} | {:.2f} | {:.3g} | {:.4f} | {} "
          "| {} / {} |\n",
          single_description(*p.rrta), p.rrta->triangles, p.rrta->lights, p.rrta->width,
          p.rrta->height, seconds(p.rrta->total_s), seconds(l.total_s), seconds(l.preprocess_s),
          speedup(p), l.step, l.rmse, psnr(l.psnr_db), megabytes(p.rrta->peak_rss_bytes),
          megabytes(l.peak_rss_bytes));
    }
  if (table.str().empty()) return;
  md << "## "
     << (target && model ? "The far view, the close-up and a real model"
         : target        ? "The far view and the close-up"
                         : "A real model")
     << "\n\n";
  md << "| configuration | triangles | lights | resolution | RRTA s | LMM s | LMM preprocess s | "
        "speed-up | LMM h | LMM RMSE | PSNR dB | peak RSS MB (RRTA / LMM) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n"
     << table.str() << "\n";
}

}  // namespace

double fitted_exponent(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!(x[i] > 0 && y[i] > 0)) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    ++n;
  }
  const double d = n * sxx - sx * sx;
  if (n < 2 || !(std::abs(d) > 0)) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / d;
}

// What the bench saw of its own timings: the repetitions' spread and the other processes' load
// (absent from bench.csv files older than those columns).
std::string timing_quality(const std::vector<BenchRow>& rows) {
  int reruns = 0;
  double worst_others = 0.0, worst_spread = 1.0;
  const BenchRow* widest = nullptr;
  for (const BenchRow& r : rows) {
    reruns += r.reruns;
    worst_others = std::max(worst_others, r.others_cpu);
    // Timings under 0.05 s are too short for their spread to say much.
    if (r.total_min_s > 0.05 && r.total_max_s / r.total_min_s > worst_spread) {
      worst_spread = r.total_max_s / r.total_min_s;
      widest = &r;
    }
  }
  if (!widest && reruns == 0 && worst_others == 0.0) return {};
  std::string text = fmt::format(
      "Timing quality: other processes used at most {:.1f} % of the machine during a kept "
      "repetition; {} repetition(s) disturbed by more than {:.0f} % were run again. ",
      100.0 * worst_others, reruns, 100.0 * kDisturbanceLimit);
  if (widest)
    text += fmt::format(
        "The widest spread of a timing's repetitions (max / min of total time, "
        "columns total_min_s and total_max_s of bench.csv) is {:.2f} ({} {}, "
        "{} lights).",
        worst_spread, widest->scene, widest->method, widest->lights);
  return text + "\n\n";
}

ReportResult write_report(const std::vector<BenchRow>& rows, const ReportOptions& o) {
  if (rows.empty()) throw UsageError("no bench rows to report (run `lmm bench` first)");
  fs::create_directories(o.out_dir);
  ReportResult result;
  std::ostringstream md;
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  md << "# Measured results\n\n";
  md << "Generated by `lmm report` on " << date << " from " << o.source << ".\n\n";
  md << (o.info ? describe_bench_info(*o.info)
                : std::string("The bench that wrote these rows recorded no machine or build "
                              "(bench_info.json, written since December 2026)."))
     << " One process; every time is the median of " << rows.front().repeats
     << " runs with RRTA and LMM interleaved. Times are BVH build + "
        "preprocessing + render; LMM's error is against the RRTA render of the same scene, "
        "lights, resolution and shadow mode.\n\n";
  md << timing_quality(rows);
  // A link only where the notes are beside the page (docs/results/); out/report has none.
  md << "Hand-written measurements (the paper's figures, the profiling passes, the refracted "
        "path search, raw Embree throughput): "
     << (fs::exists(fs::path(o.out_dir) / "notes.md") ? "[notes.md](notes.md)"
                                                      : "`docs/results/notes.md` in the repository")
     << ".\n\n";

  const std::vector<Pair> lights = pairs_of(rows, "lights"),
                          refracted = pairs_of(rows, "refracted");
  const std::vector<Pair> triangles = pairs_of(rows, "triangles"),
                          resolution = pairs_of(rows, "resolution"),
                          frontier = pairs_of(rows, "frontier");

  md << "## The answers\n\n";
  auto crossover = [&](const std::vector<Pair>& pairs, const char* what) {
    if (pairs.empty()) return;
    const Pair* first = nullptr;
    for (const Pair& p : pairs)
      if (speedup(p) > 1.0) {
        first = &p;
        break;
      }
    if (first)
      md << fmt::format("- {}: LMM is faster from {} light(s) on ({:.2f}x there).\n", what,
                        first->rrta->lights, speedup(*first));
    else
      md << fmt::format("- {}: LMM is not faster up to {} lights.\n", what,
                        pairs.back().rrta->lights);
    for (const Pair& p : pairs)
      if (p.rrta->lights == 64 || p.rrta->lights == 256)
        md << fmt::format("  - {} lights: speed-up {:.2f}, LMM RMSE {:.4f}.\n", p.rrta->lights,
                          speedup(p), p.lmm.empty() ? 0.0 : p.lmm.front()->rmse);
  };
  crossover(lights, "Straight shadows");
  crossover(refracted, "Refracted shadows");
  const ComparisonPage comparisons = comparison_sections(rows, o, result);
  md << comparisons.answers;
  auto growth = [&](const std::vector<Pair>& pairs, const char* what, auto x_of) {
    if (pairs.size() < 2) return;
    std::vector<double> x, rt, lt;
    for (const Pair& p : pairs) {
      if (p.lmm.empty()) continue;
      x.push_back(x_of(*p.rrta));
      rt.push_back(p.rrta->total_s);
      lt.push_back(p.lmm.front()->total_s);
    }
    md << fmt::format(
        "- Time against {}: RRTA ~ {}^{:.2f}, LMM ~ {}^{:.2f} (least squares on "
        "log-log, {} points).\n",
        what, what, fitted_exponent(x, rt), what, fitted_exponent(x, lt), x.size());
  };
  growth(triangles, "triangles", [](const BenchRow& r) { return double(r.triangles); });
  growth(resolution, "pixels", [](const BenchRow& r) { return double(r.width) * r.height; });
  if (!frontier.empty() && !frontier.front().lmm.empty()) {
    double best = 1e300, worst = 0;
    for (const BenchRow* l : frontier.front().lmm) {
      best = std::min(best, l->rmse);
      worst = std::max(worst, l->rmse);
    }
    md << fmt::format(
        "- LMM's error over its (h, kl) settings: RMSE {:.4f} to {:.4f} (table "
        "below).\n",
        best, worst);
  }
  for (const Pair& p : pairs_of(rows, "model"))
    if (!p.lmm.empty())
      md << fmt::format("- {}. {} lights, {}x{}: speed-up {:.2f}, LMM RMSE {:.4f} (h {:.3g}).\n",
                        single_description(*p.rrta), p.rrta->lights, p.rrta->width, p.rrta->height,
                        speedup(p), p.lmm.front()->rmse, p.lmm.front()->step);
  for (const char* sweep : {"target", "target_closeup", "target_large"})
    for (const Pair& p : pairs_of(rows, sweep))
      if (!p.lmm.empty())
        md << fmt::format(
            "- {}. {} triangles, {} lights, {}x{}: RRTA {} s, LMM {} s ({} s "
            "preprocessing), speed-up {:.2f}, LMM RMSE {:.4f}, "
            "peak memory {} MB (LMM) / {} MB (RRTA).\n",
            single_description(*p.rrta), p.rrta->triangles, p.rrta->lights, p.rrta->width,
            p.rrta->height, seconds(p.rrta->total_s), seconds(p.lmm.front()->total_s),
            seconds(p.lmm.front()->preprocess_s), speedup(p), p.lmm.front()->rmse,
            megabytes(p.lmm.front()->peak_rss_bytes), megabytes(p.rrta->peak_rss_bytes));
  // Against the raw Embree limit: the time the same rays take in Embree's own best loops.
  std::ostringstream limit_md;
  for (const std::string& scene : [&] {
         std::vector<std::string> names;
         for (const BenchLimit& l : o.limits)
           if (std::find(names.begin(), names.end(), l.scene) == names.end())
             names.push_back(l.scene);
         return names;
       }()) {
    auto best = [&](const std::string& kind) {
      double rate = 0.0;
      for (const BenchLimit& l : o.limits)
        if (l.scene == scene && l.kind == kind) rate = std::max(rate, l.mrays_per_s);
      return rate * 1e6;
    };
    const double primary = best("primary"), segment = best("segment");
    const double shadow = best("shadow+kt") > 0 ? best("shadow+kt") : best("shadow");
    for (const BenchRow& r : rows) {
      if (r.scene != scene || (r.sweep != "lights" && r.sweep != "triangles")) continue;
      if (!(primary > 0 && shadow > 0 && segment > 0 && r.render_s > 0)) continue;
      const double raw = double(r.intersect_rays) / primary + double(r.shadow_rays) / shadow +
                         double(r.segments) / segment;
      const double ratio = r.render_s / raw;
      limit_md << fmt::format("| {} | {} | {} | {} | {} | {:.1f} | {:.3f} | {:.3f} | {:.2f} |\n",
                              scene, r.method, r.intersect_rays, r.shadow_rays, r.segments,
                              double(r.rays) / r.render_s * 1e-6, r.render_s, raw, ratio);
      if (r.method == "rrta")
        md << fmt::format(
            "- Raw Embree limit, {}: RRTA's render takes {:.2f}x the time Embree's "
            "best loops need for the same rays ({:.0f} % of the limit).\n",
            scene, ratio, 100.0 / ratio);
    }
  }
  if (o.limits.empty())
    md << "- The fraction of raw Embree throughput reached: run `lmm bench` with limits (the "
          "quick and full presets) or `lmm embree-limit`.\n";
  md << "\n";

  lights_section(md, lights, "Time against the number of lights (straight shadows)", "lights", o,
                 result);
  lights_section(md, refracted, "Time against the number of lights (refracted shadows)",
                 "lights_refracted", o, result);

  if (!triangles.empty()) {
    md << fmt::format(
        "## Time against triangles (generated sphere fields, {} lights, h {:.3g})\n\n",
        triangles.front().rrta->lights,
        triangles.front().lmm.empty() ? 0.0 : triangles.front().lmm.front()->step);
    md << "Peak memory is the resident set's peak during the run; the marginal bytes per "
          "triangle compare it with the smallest scene's run (the libraries' own ~130 MB "
          "cancel), the bytes per lattice point LMM's peak with RRTA's on the same scene.\n\n";
    md << "| triangles | load s | load s per M | RRTA s | LMM s | speed-up | LMM h | LMM RMSE | "
          "RRTA peak MB | LMM peak MB | RRTA bytes per triangle | LMM bytes per triangle | "
          "lattice points | LMM bytes per lattice point |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    Series rrta{"RRTA", {}}, lmm{"LMM", {}};
    const Pair* smallest = nullptr;
    for (const Pair& p : triangles)
      if (!p.lmm.empty() && (!smallest || p.rrta->triangles < smallest->rrta->triangles))
        smallest = &p;
    auto marginal = [&](const BenchRow& r, const BenchRow& base) {
      if (r.triangles <= base.triangles) return std::string("-");
      return fmt::format("{:.0f}", (double(r.peak_rss_bytes) - double(base.peak_rss_bytes)) /
                                       double(r.triangles - base.triangles));
    };
    for (const Pair& p : triangles) {
      if (p.lmm.empty()) continue;
      const BenchRow& l = *p.lmm.front();
      const std::string per_point =
          l.lattice_points > 0 && l.peak_rss_bytes > p.rrta->peak_rss_bytes
              ? fmt::format("{:.0f}", double(l.peak_rss_bytes - p.rrta->peak_rss_bytes) /
                                          double(l.lattice_points))
              : std::string("-");
      md << fmt::format(
          "| {} | {} | {:.3f} | {} | {} | {:.2f} | {:.3g} | {:.4f} | {} | {} | {} | "
          "{} | {} | {} |\n",
          p.rrta->triangles, seconds(p.rrta->load_s),
          p.rrta->load_s / (double(p.rrta->triangles) * 1e-6), seconds(p.rrta->total_s),
          seconds(l.total_s), speedup(p), l.step, l.rmse, megabytes(p.rrta->peak_rss_bytes),
          megabytes(l.peak_rss_bytes), marginal(*p.rrta, *smallest->rrta),
          marginal(l, *smallest->lmm.front()), l.lattice_points, per_point);
      rrta.points.push_back({double(p.rrta->triangles), p.rrta->total_s});
      lmm.points.push_back({double(l.triangles), l.total_s});
    }
    md << "\n"
       << image_line("triangles", plot(o, "triangles", "triangles", "total time s", true, true,
                                       {rrta, lmm}, "", result));
  }
  if (!resolution.empty()) {
    md << "## Time against resolution (16 lights)\n\n";
    md << "| resolution | pixels | RRTA s | LMM s | speed-up | LMM RMSE |\n"
          "|---|---|---|---|---|---|\n";
    Series rrta{"RRTA", {}}, lmm{"LMM", {}};
    for (const Pair& p : resolution) {
      if (p.lmm.empty()) continue;
      const double pixels = double(p.rrta->width) * p.rrta->height;
      md << fmt::format("| {}x{} | {:.0f} | {} | {} | {:.2f} | {:.4f} |\n", p.rrta->width,
                        p.rrta->height, pixels, seconds(p.rrta->total_s),
                        seconds(p.lmm.front()->total_s), speedup(p), p.lmm.front()->rmse);
      rrta.points.push_back({pixels, p.rrta->total_s});
      lmm.points.push_back({pixels, p.lmm.front()->total_s});
    }
    md << "\n"
       << image_line("resolution", plot(o, "resolution", "pixels", "total time s", true, true,
                                        {rrta, lmm}, "", result));
  }
  single_section(md, rows);
  if (!frontier.empty() && !frontier.front().lmm.empty()) {
    const Pair& p = frontier.front();
    md << fmt::format("## LMM's error against time over (h, kl) ({}, {}x{}; RRTA {} s)\n\n",
                      p.rrta->scene, p.rrta->width, p.rrta->height, seconds(p.rrta->total_s));
    md << "Psi's weight: `mean` is the paper's plain mean (method `lmm`), `smooth` the kernel "
          "that fades each lattice point out towards the sphere's edge (method `lmm-smooth`).\n\n";
    md << "| weight | h | kl | LMM s | preprocess s | RMSE | rel. MSE | PSNR dB | max error |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    std::map<std::pair<std::string, double>, Series> by_kl;
    for (const BenchRow* l : p.lmm) {
      const std::string weight = l->method == "lmm-smooth" ? "smooth" : "mean";
      md << fmt::format("| {} | {:.3g} | {:.3g} | {} | {} | {:.4f} | {:.5f} | {} | {:.3f} |\n",
                        weight, l->step, l->kl, seconds(l->total_s), seconds(l->preprocess_s),
                        l->rmse, l->rel_mse, psnr(l->psnr_db), l->max_err);
      Series& s = by_kl[{weight, l->kl}];
      s.title = fmt::format("LMM {}, kl = {:.3g}", weight, l->kl);
      s.points.push_back({l->total_s, l->rmse});
    }
    std::vector<Series> series;
    for (auto& [key, s] : by_kl) series.push_back(s);
    const std::string rrta_line = fmt::format(
        "set arrow from {:.9g}, graph 0 to {:.9g}, graph 1 nohead lw 2 dt 2\n"
        "set label 'RRTA time' at {:.9g}, graph 0.95 offset 0.5,0\n",
        p.rrta->total_s, p.rrta->total_s, p.rrta->total_s);
    md << "\n"
       << image_line("frontier", plot(o, "frontier", "LMM total time s", "RMSE against RRTA", true,
                                      true, series, rrta_line, result));
  }
  if (!limit_md.str().empty()) {
    md << "## Against the raw Embree limit\n\n";
    md << "The render phase's rays by kind, and the time Embree's best loop for each kind "
          "(`lmm_embree_microbench`, the same passes as `lmm embree-limit`, measured by this "
          "bench on the same scene) needs for them: primary for closest-hit rays, shadow "
          "(with the kt filter where the scene has semitransparent meshes) for shadow rays, "
          "segment for light-mesh segments. Raw rates per kind are in `limits.csv`. LMM's render "
          "is bound by formula (5)'s arithmetic over the lights, not by its few rays, which its "
          "large ratio shows.\n\n";
    md << "| scene | method | closest-hit rays | shadow rays | segments | Mrays/s | render s | "
          "raw Embree s | ratio |\n|---|---|---|---|---|---|---|---|---|\n"
       << limit_md.str() << "\n";
  }
  md << comparisons.sections;
  md << sheets_section(rows, o.sheets_dir, o.out_dir, result.sheets);
  md << "## Raw rows\n\nThe rows behind this page, one per configuration and method, are in "
        "`bench.csv` beside it (columns: sweep, scene, method, shadows, triangles, lights, width, "
        "height, step, kl, load_s, build_s, preprocess_s, render_s, total_s, rays, segments, rmse, "
        "rel_mse, psnr_db, max_err, peak_rss_bytes, repeats, intersect_rays, shadow_rays, "
        "lattice_points, and in newer files the spread of each timing, build_min_s to "
        "total_max_s, the other processes' share of the machine, others_cpu, the reruns of "
        "disturbed repetitions, reruns, the sampled lights K of the baseline, light_samples, and "
        "the frames of an orbit, frames; a frames row's times are sums over its frames and its "
        "min and max the fastest and slowest frame).\n";

  result.markdown = (fs::path(o.out_dir) / "README.md").string();
  std::ofstream out(result.markdown);
  if (!out) throw IoError("cannot write " + result.markdown);
  out << md.str();
  out.close();
  if (!out) throw IoError("cannot write " + result.markdown);
  result.html = write_html_report(md.str(), viewer_configs(o.images_dir), o.out_dir);
  return result;
}

}  // namespace lmm
