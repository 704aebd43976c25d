#include "apps/bench/bench_report_compare.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "apps/bench/bench_plot.h"

namespace lmm {
namespace {

// One configuration of a comparison sweep: exact RRTA, then LMM (the first row is the renderer's
// default setting) and RRTA with sampled lights.
struct Group {
  const BenchRow* rrta = nullptr;
  std::vector<const BenchRow*> lmm, sampled;
};

std::vector<Group> groups_of(const std::vector<BenchRow>& rows, const std::string& sweep) {
  std::vector<Group> out;
  for (const BenchRow& r : rows) {
    if (r.sweep != sweep) continue;
    if (r.method == "rrta") {
      out.push_back({&r, {}, {}});
    } else if (!out.empty() && out.back().rrta->scene == r.scene &&
               out.back().rrta->width == r.width && out.back().rrta->height == r.height) {
      (r.method == "rrta-sampled" ? out.back().sampled : out.back().lmm).push_back(&r);
    }
  }
  return out;
}

std::string title_of(const BenchRow& r) {
  return fmt::format("{}, {} triangles, {} lights, {} shadows, {}x{}", r.scene, r.triangles,
                     r.lights, r.shadows, r.width, r.height);
}

std::string plot_name(const BenchRow& r) {
  std::string name = "compare_" + r.scene + "_" + r.shadows;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  return name;
}

double rel_rmse(const BenchRow& r) { return std::sqrt(std::max(0.0, r.rel_mse)); }

// The smallest error among the rows within the time budget; NaN when none fits.
double best_error_within(const std::vector<const BenchRow*>& rows, double budget) {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (const BenchRow* r : rows)
    if (r->total_s <= budget && !(r->rmse >= best)) best = r->rmse;
  return best;
}

// The least time among the rows whose error is at most `error`; NaN when none reaches it.
double time_to_reach(const std::vector<const BenchRow*>& rows, double error) {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (const BenchRow* r : rows)
    if (r->rmse <= error && !(r->total_s >= best)) best = r->total_s;
  return best;
}

std::string number_or(double v, const char* format, const char* otherwise) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : otherwise;
}

// Which has the lower error at this budget: "LMM", "sampled" or "-" (neither fits).
std::string winner(double lmm, double sampled) {
  if (!std::isfinite(lmm) && !std::isfinite(sampled)) return "-";
  if (!std::isfinite(sampled) || (std::isfinite(lmm) && lmm <= sampled)) return "LMM";
  return "sampled";
}

Series series_of(const std::string& title, const std::vector<const BenchRow*>& rows,
                 double (*error)(const BenchRow&)) {
  Series s{title, {}, false};
  std::vector<const BenchRow*> sorted = rows;
  std::sort(sorted.begin(), sorted.end(),
            [](const BenchRow* a, const BenchRow* b) { return a->total_s < b->total_s; });
  for (const BenchRow* r : sorted)
    if (r->total_s > 0 && error(*r) > 0) s.points.push_back({r->total_s, error(*r)});
  return s;
}

double plain_rmse(const BenchRow& r) { return r.rmse; }

std::string compare_section(const std::vector<Group>& groups, const ReportOptions& o,
                            ReportResult& result, std::string& answers) {
  if (groups.empty()) return {};
  std::ostringstream md, equal_time, equal_error;
  md << "## Error against time: LMM and sampled lights against exact RRTA\n\n"
        "For each configuration, LMM over (h, kl) with the smooth Psi weight (the renderer's "
        "default setting, h at the scene's default step and kl 1.5, is the first row) and RRTA "
        "tracing K shadow rays per shading point to lights drawn in proportion to their "
        "unshadowed contribution (`--light-samples K`), each against exact RRTA (every light). "
        "Times are BVH build + preprocessing + render. The plots are log-log; the dashed line "
        "is exact RRTA's time (its error is 0).\n\n";
  equal_time << "### At equal time\n\nThe lowest RMSE each method reaches within a time budget "
                "(`-`: none of its settings fits): exact RRTA's own time, and a quarter of it.\n\n"
                "| configuration | budget | s | LMM RMSE | sampled RMSE | lower error |\n"
                "|---|---|---|---|---|---|\n";
  equal_error << "### At equal error\n\nThe least time each method needs to reach the error of "
                 "LMM at its default setting (`not reached`: no setting of that method gets "
                 "there; exact RRTA has error 0).\n\n"
                 "| configuration | target RMSE | exact RRTA s | LMM s | sampled s (K) | faster |\n"
                 "|---|---|---|---|---|---|\n";
  std::vector<std::string> sampling_wins;
  for (const Group& g : groups) {
    if (g.lmm.empty()) continue;
    const BenchRow& r = *g.rrta;
    md << "### " << title_of(r) << "\n\n";
    const std::string arrow = fmt::format(
        "set arrow from {0:.9g}, graph 0 to {0:.9g}, graph 1 nohead dt 2 lc rgb 'black'\n"
        "set label 'exact RRTA' at {0:.9g}, graph 0.95 right offset -0.5,0\n",
        r.total_s);
    std::vector<Panel> panels = {
        {"RMSE", "RMSE against exact RRTA",
         {series_of("LMM (h, kl)", g.lmm, plain_rmse),
          series_of("RRTA, K sampled lights", g.sampled, plain_rmse)},
         arrow},
        {"relative RMSE", "relative RMSE against exact RRTA",
         {series_of("LMM (h, kl)", g.lmm, rel_rmse),
          series_of("RRTA, K sampled lights", g.sampled, rel_rmse)},
         arrow}};
    for (Panel& p : panels) p.series[0].points_only = true;
    const std::string name = plot_name(r);
    if (plot_panels(o, name, "total time s", panels, result))
      md << "![" << name << "](plots/" << name << ".svg)\n\n";
    md << "| method | h | kl | K | total s | RMSE | relative RMSE | PSNR dB |\n"
          "|---|---|---|---|---|---|---|---|\n";
    md << fmt::format("| exact RRTA | | | all | {:.3f} | 0 | 0 | inf |\n", r.total_s);
    for (const BenchRow* l : g.lmm)
      md << fmt::format("| LMM{} | {:.3g} | {:.3g} | | {:.3f} | {:.4f} | {:.4f} | {:.2f} |\n",
                        l == g.lmm.front() ? " (default)" : "", l->step, l->kl, l->total_s,
                        l->rmse, rel_rmse(*l), l->psnr_db);
    for (const BenchRow* s : g.sampled)
      md << fmt::format("| sampled | | | {} | {:.3f} | {:.4f} | {:.4f} | {:.2f} |\n",
                        s->light_samples, s->total_s, s->rmse, rel_rmse(*s), s->psnr_db);
    md << "\n";

    const std::string config = fmt::format("{} ({} shadows)", r.scene, r.shadows);
    for (const auto& [label, budget] :
         {std::pair<std::string, double>{"exact RRTA's time", r.total_s},
          std::pair<std::string, double>{"a quarter of it", r.total_s / 4}}) {
      const double l = best_error_within(g.lmm, budget), s = best_error_within(g.sampled, budget);
      equal_time << fmt::format("| {} | {} | {:.3f} | {} | {} | {} |\n", config, label, budget,
                                number_or(l, "{:.4f}", "-"), number_or(s, "{:.4f}", "-"),
                                winner(l, s));
      if (budget == r.total_s && winner(l, s) == "sampled") sampling_wins.push_back(config);
    }
    const BenchRow& def = *g.lmm.front();
    const double lt = time_to_reach(g.lmm, def.rmse), st = time_to_reach(g.sampled, def.rmse);
    int k = 0;
    for (const BenchRow* s : g.sampled)
      if (s->total_s == st && s->rmse <= def.rmse) k = s->light_samples;
    const bool sampled_faster = std::isfinite(st) && st < lt;
    equal_error << fmt::format(
        "| {} | {:.4f} | {:.3f} | {:.3f} | {} | {} |\n", config, def.rmse, r.total_s, lt,
        std::isfinite(st) ? fmt::format("{:.3f} ({})", st, k) : std::string("not reached"),
        sampled_faster ? "sampled" : (r.total_s < lt ? "exact RRTA" : "LMM"));
  }
  answers += fmt::format(
      "- At exact RRTA's time, the sampling baseline has a lower error than LMM on {} of {} "
      "compared configurations{}.\n",
      sampling_wins.size(), groups.size(),
      sampling_wins.empty() ? std::string()
                            : ": " + fmt::format("{}", fmt::join(sampling_wins, ", ")));
  return md.str() + equal_time.str() + "\n" + equal_error.str() + "\n";
}

std::string crossover_section(const std::vector<Group>& groups, const ReportOptions& o,
                              ReportResult& result, std::string& answers) {
  if (groups.empty()) return {};
  std::ostringstream md;
  md << "## The crossover map: LMM's speed-up over lights x triangles\n\n"
        "RRTA's total time over LMM's at its default setting (above 1: LMM is faster), on "
        "generated sphere fields with straight shadows and on the paper scene with its glass "
        "ball as a mesh of that many triangles with refracted shadows.\n\n";
  for (const std::string shadows : {"straight", "refracted"}) {
    std::map<uint64_t, std::map<uint64_t, double>> grid;  // triangles -> lights -> speed-up
    std::vector<uint64_t> all_lights;
    for (const Group& g : groups)
      if (g.rrta->shadows == shadows && !g.lmm.empty() && g.lmm.front()->total_s > 0) {
        grid[g.rrta->triangles][g.rrta->lights] = g.rrta->total_s / g.lmm.front()->total_s;
        if (std::find(all_lights.begin(), all_lights.end(), g.rrta->lights) == all_lights.end())
          all_lights.push_back(g.rrta->lights);
      }
    if (grid.empty()) continue;
    std::sort(all_lights.begin(), all_lights.end());
    md << "### " << shadows << " shadows\n\n| triangles \\ lights |";
    for (uint64_t l : all_lights) md << " " << l << " |";
    md << "\n|---|";
    for (size_t i = 0; i < all_lights.size(); ++i) md << "---|";
    md << "\n";
    std::string data, ytics, xtics;
    int y = 0;
    for (const auto& [triangles, by_lights] : grid) {
      md << "| " << triangles << " |";
      for (size_t x = 0; x < all_lights.size(); ++x) {
        const auto it = by_lights.find(all_lights[x]);
        if (it == by_lights.end()) {
          md << " |";
          continue;
        }
        md << (it->second > 1 ? fmt::format(" **{:.2f}** |", it->second)
                              : fmt::format(" {:.2f} |", it->second));
        data += fmt::format("{} {} {:.6g}\n", x, y, std::log2(it->second));
      }
      md << "\n";
      ytics += fmt::format("{}'{}' {}", y ? ", " : "", triangles, y);
      ++y;
    }
    for (size_t x = 0; x < all_lights.size(); ++x)
      xtics += fmt::format("{}'{}' {}", x ? ", " : "", all_lights[x], x);
    const std::string name = "crossover_" + shadows;
    const std::string setup =
        "$map << EOD\n" + data + "EOD\n" + "set xtics (" + xtics + ")\nset ytics (" + ytics +
        ")\nset xlabel 'point lights'\nset ylabel 'triangles'\nset cblabel 'log2 speed-up "
        "(RRTA s / LMM s)'\nset palette defined (-4 '#3b4cc0', 0 '#f7f7f7', 4 '#b40426')\n"
        "set cbrange [-4:4]\nset title 'LMM speed-up, " + shadows + " shadows (red: LMM faster)'\n"
        "set xrange [-0.5:" + std::to_string(all_lights.size()) + "-0.5]\nset yrange [-0.5:" +
        std::to_string(y) + "-0.5]\n";
    md << "\n";
    // Boxes rather than "with image", which needs two cells along each axis; each cell labelled
    // with its speed-up.
    if (draw_gnuplot(o, name, setup,
                     "plot $map using 1:2:(0.5):(0.5):3 with boxxyerror fc palette fs solid "
                     "noborder notitle, $map using 1:2:(sprintf('%.2f', 2**$3)) with labels "
                     "notitle",
                     {640, 420}, result))
      md << "![" << name << "](plots/" << name << ".svg)\n\n";
    int faster = 0, cells = 0;
    for (const auto& [t, by_lights] : grid)
      for (const auto& [l, s] : by_lights) {
        ++cells;
        faster += s > 1;
      }
    answers += fmt::format("- Crossover map, {} shadows: LMM is faster on {} of {} (lights, "
                           "triangles) cells.\n",
                           shadows, faster, cells);
  }
  return md.str();
}

std::string frames_section(const std::vector<BenchRow>& rows, std::string& answers) {
  const BenchRow *rrta = nullptr, *lmm = nullptr;
  for (const BenchRow& r : rows)
    if (r.sweep == "frames") (r.method == "rrta" ? rrta : lmm) = &r;
  if (!rrta || !lmm || rrta->frames <= 0) return {};
  std::ostringstream md;
  md << "## Frames: one cached light mesh for a camera path\n\n"
     << fmt::format("{} frames of {} ({} lights, {}x{}) along a 60-degree arc about the scene's "
                    "centre: RRTA renders each frame, LMM computes its light mesh once (every "
                    "lattice point near a surface, since the cache serves every view) and reads "
                    "the cache for the other frames. LMM's error is the mean of the frames' RMSE "
                    "against RRTA's.\n\n",
                    rrta->frames, rrta->scene, rrta->lights, rrta->width, rrta->height)
     << "| method | frames | total s | per frame s | slowest frame s | fastest frame s | "
        "RMSE |\n|---|---|---|---|---|---|---|\n";
  for (const BenchRow* r : {rrta, lmm})
    md << fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {} |\n",
                      r == rrta ? "RRTA" : "LMM", r->frames, r->total_s, r->total_s / r->frames,
                      r->total_max_s, r->total_min_s,
                      r == rrta ? std::string("0 (the reference)") : fmt::format("{:.4f}", r->rmse));
  const double speedup = lmm->total_s > 0 ? rrta->total_s / lmm->total_s : 0.0;
  md << fmt::format("\nOver the {} frames LMM's speed-up is {:.2f} (its first frame, with the "
                    "preprocessing, {:.3f} s; RRTA's frames {:.3f} s each).\n\n",
                    lmm->frames, speedup, lmm->total_max_s, rrta->total_s / rrta->frames);
  answers += fmt::format("- Frames: {} frames from one cached light mesh, LMM {:.2f}x faster "
                         "than RRTA in total.\n",
                         lmm->frames, speedup);
  return md.str();
}

}  // namespace

ComparisonPage comparison_sections(const std::vector<BenchRow>& rows, const ReportOptions& o,
                                   ReportResult& result) {
  ComparisonPage page;
  page.sections += compare_section(groups_of(rows, "compare"), o, result, page.answers);
  page.sections += crossover_section(groups_of(rows, "crossover"), o, result, page.answers);
  page.sections += frames_section(rows, page.answers);
  return page;
}

}  // namespace lmm
