// `lmm bench` and `lmm report` on the tiny test preset: the rows, their error reference, the CSV
// round trip, the fitted exponents, the contact sheets, the page with its plots and sheets.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "apps/bench/bench_report.h"
#include "apps/bench/bench_runner.h"
#include "apps/bench/bench_sheets.h"
#include "core/image_compare.h"
#include "core/image_io.h"
#include "core/scene_loader.h"
#include "integrators/render_job.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

// Whether an executable of that name is on PATH: the plots are drawn only where gnuplot is.
bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && ::access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

fs::path work_dir(const char* name) {
  const fs::path dir = fs::path(LMM_BINARY_DIR) / "bench_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

class TinyBench : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest -j runs these tests as separate processes at once.
    dir = new fs::path(work_dir(("tiny_" + std::to_string(::getpid())).c_str()));
    BenchOptions o;
    o.preset = BenchPreset::Test;
    o.scenes_dir = std::string(LMM_SOURCE_DIR) + "/scenes/paper";
    o.work_dir = dir->string();
    result = new BenchResult(run_bench(o));
    rows = &result->rows;
  }
  static void TearDownTestSuite() {
    delete result;
    fs::remove_all(*dir);
    delete dir;
  }
  static BenchResult* result;
  static std::vector<BenchRow>* rows;
  static fs::path* dir;
};
BenchResult* TinyBench::result = nullptr;
std::vector<BenchRow>* TinyBench::rows = nullptr;
fs::path* TinyBench::dir = nullptr;

TEST_F(TinyBench, EverySweepHasItsRowsWithRrtaFirst) {
  // lights 1 and 4, refracted 1, resolutions 32x18 and 64x36, one frontier setting, 1000
  // triangles: each an RRTA row and an LMM row; the frontier also an LMM row with the smooth
  // Psi weight, right after its mean row.
  // (The comparison sweeps, after these, are checked by the next test.)
  const std::set<std::string> growth = {"lights", "refracted", "resolution", "frontier",
                                        "triangles"};
  size_t growth_rows = 0;
  while (growth_rows < rows->size() && growth.count((*rows)[growth_rows].sweep)) ++growth_rows;
  ASSERT_EQ(growth_rows, 15u);
  std::multiset<std::string> sweeps;
  std::vector<const BenchRow*> pairs;
  for (size_t i = 0; i < growth_rows; ++i)
    if ((*rows)[i].method != "lmm-smooth") pairs.push_back(&(*rows)[i]);
  ASSERT_EQ(pairs.size(), 14u);
  for (size_t i = 0; i < growth_rows; ++i) {
    if ((*rows)[i].method != "lmm-smooth") continue;
    const BenchRow& mean = (*rows)[i - 1];
    const BenchRow& smooth = (*rows)[i];
    EXPECT_EQ(smooth.sweep, "frontier");
    EXPECT_EQ(mean.method, "lmm");
    EXPECT_EQ(mean.step, smooth.step);
    EXPECT_EQ(mean.kl, smooth.kl);
    EXPECT_GT(smooth.rmse, 0.0);
    EXPECT_NE(smooth.rmse, mean.rmse);  // a different image
  }
  for (size_t i = 0; i < pairs.size(); i += 2) {
    const BenchRow& r = *pairs[i];
    const BenchRow& l = *pairs[i + 1];
    sweeps.insert(r.sweep);
    EXPECT_EQ(r.method, "rrta");
    EXPECT_EQ(l.method, "lmm");
    EXPECT_EQ(r.scene, l.scene);
    EXPECT_EQ(r.lights, l.lights);
    EXPECT_EQ(r.width, l.width);
    EXPECT_EQ(r.shadows, l.shadows);
    EXPECT_GT(l.step, 0.0);
    EXPECT_GT(r.total_s, 0.0);
    EXPECT_NEAR(r.total_s, r.build_s + r.preprocess_s + r.render_s, 1e-6 + 1e-3 * r.total_s);
    EXPECT_GT(r.rays, 0u);
    // Psi's segment tests (most are proven clear) stay below RRTA's rays.
    EXPECT_LT(l.segments, r.rays);
    EXPECT_GT(l.peak_rss_bytes, 0u);
    EXPECT_EQ(r.lattice_points, 0u);
    EXPECT_GT(l.lattice_points, 0u);
  }
  EXPECT_EQ(sweeps.count("lights"), 2u);
  EXPECT_EQ(sweeps.count("refracted"), 1u);
  EXPECT_EQ(sweeps.count("resolution"), 2u);
  EXPECT_EQ(sweeps.count("frontier"), 1u);
  EXPECT_EQ(sweeps.count("triangles"), 1u);
  EXPECT_EQ((*rows)[0].lights, 1u);
  EXPECT_EQ((*rows)[2].lights, 4u);
  EXPECT_EQ((*rows)[4].shadows, "refracted");
}

// compare: exact RRTA, LMM at the default setting first then the grid, then RRTA with each
// sampled light count below the lights, all with their error against the exact render;
// crossover: RRTA and default LMM per (lights, triangles) cell in both shadow modes; frames:
// the orbit's two rows, times summed over the frames.
TEST_F(TinyBench, ComparisonSweepsHaveTheirRows) {
  std::vector<const BenchRow*> compare, crossover, frames;
  for (const BenchRow& r : *rows)
    (r.sweep == "compare" ? compare : r.sweep == "crossover" ? crossover : frames).push_back(&r);
  frames.erase(std::remove_if(frames.begin(), frames.end(),
                              [](const BenchRow* r) { return r->sweep != "frames"; }),
               frames.end());
  // Test preset: 4 lights, LMM at h 0.15 (default) and 0.3, K = 1 and 2.
  ASSERT_EQ(compare.size(), 5u);
  EXPECT_EQ(compare[0]->method, "rrta");
  EXPECT_EQ(compare[1]->method, "lmm-smooth");
  EXPECT_EQ(compare[1]->step, 0.15);
  EXPECT_EQ(compare[2]->step, 0.3);
  for (int i : {3, 4}) {
    EXPECT_EQ(compare[i]->method, "rrta-sampled");
    EXPECT_EQ(compare[i]->light_samples, i - 2);
    EXPECT_GT(compare[i]->rmse, 0.0);  // an estimate, not the exact image
    EXPECT_LT(compare[i]->shadow_rays, compare[0]->shadow_rays);
  }
  EXPECT_GT(compare[3]->rmse, compare[4]->rmse);  // more samples, less noise
  ASSERT_EQ(crossover.size(), 6u);  // (1, 4 lights) x 1000 triangles straight, 1 light refracted
  for (size_t i = 0; i < crossover.size(); i += 2) {
    EXPECT_EQ(crossover[i]->method, "rrta");
    EXPECT_EQ(crossover[i + 1]->method, "lmm-smooth");
    EXPECT_EQ(crossover[i]->scene, crossover[i + 1]->scene);
  }
  EXPECT_EQ(crossover[4]->shadows, "refracted");
  ASSERT_EQ(frames.size(), 2u);
  for (const BenchRow* r : frames) {
    EXPECT_EQ(r->frames, 2);
    EXPECT_NEAR(r->total_s, r->build_s + r->preprocess_s + r->render_s, 1e-6 + 1e-3 * r->total_s);
    EXPECT_LE(r->total_min_s + r->total_max_s, r->total_s * (1 + 1e-9));  // two frames
  }
  EXPECT_GT(frames[1]->rmse, 0.0);
  // The cache is built once: the first frame preprocesses, the second reads it.
  EXPECT_GT(frames[1]->total_max_s, 2 * frames[1]->total_min_s);
}

TEST_F(TinyBench, TheErrorReferenceIsTheRrtaRender) {
  // RRTA against itself: no error. LMM: the error of its image against a fresh RRTA render of
  // the same configuration (renders are deterministic).
  const BenchRow& rrta = (*rows)[0];
  const BenchRow& lmm = (*rows)[1];
  EXPECT_EQ(rrta.rmse, 0.0);
  EXPECT_FALSE(std::isfinite(rrta.psnr_db));
  Scene scene = load_scene(std::string(LMM_SOURCE_DIR) + "/scenes/paper/spheres.json");
  scene.camera.width = rrta.width;
  scene.camera.height = rrta.height;
  IntegratorSettings job = scene.integrator;
  job.method = RenderMethod::Rrta;
  const Image reference = run_render_job(scene, job).image;
  job.method = RenderMethod::Lmm;
  job.light_mesh.step = lmm.step;
  job.light_mesh.radius_factor = lmm.kl;
  // Method `lmm` is Psi with the paper's mean, whatever the renderer's default weight.
  ASSERT_EQ(lmm.method, "lmm");
  job.light_mesh.weight = PsiWeight::Mean;
  const ImageComparison e = compare_images(run_render_job(scene, job).image, reference);
  EXPECT_GT(lmm.rmse, 0.0);
  EXPECT_NEAR(lmm.rmse, e.rmse, 1e-6 * e.rmse);
  EXPECT_NEAR(lmm.max_err, e.max_abs_diff, 1e-6);
}

TEST_F(TinyBench, TheLargestLightCountOfEachShadowModeGetsAContactSheet) {
  // The test preset has no model or target: the 4-light straight and the 1-light refracted runs.
  ASSERT_EQ(result->sheets.size(), 2u);
  EXPECT_TRUE(result->notes.empty()) << result->notes.front();
  const BenchRow* with_sheet[] = {&(*rows)[2], &(*rows)[4]};
  EXPECT_EQ(with_sheet[0]->lights, 4u);
  EXPECT_EQ(with_sheet[1]->shadows, "refracted");
  for (size_t i = 0; i < 2; ++i) {
    const BenchRow& r = *with_sheet[i];
    const BenchRow& l = *(with_sheet[i] + 1);
    const fs::path sheet = *dir / "sheets" / bench_sheet_name(r);
    EXPECT_EQ(result->sheets[i], sheet.string());
    ASSERT_TRUE(fs::exists(sheet)) << sheet;
    EXPECT_GT(fs::file_size(sheet), 1000u);
    std::ifstream png(sheet, std::ios::binary);
    char magic[8] = {};
    png.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
    // The saved renders are the ones the row's error was measured on.
    const std::string stem = sheet.stem().string();
    const Image rrta = read_exr(*dir / "images" / (stem + "_rrta.exr"));
    const Image lmm = read_exr(*dir / "images" / (stem + "_lmm.exr"));
    EXPECT_EQ(rrta.width(), r.width);
    EXPECT_EQ(rrta.height(), r.height);
    EXPECT_NEAR(compare_images(lmm, rrta).rmse, l.rmse, 1e-5 * l.rmse + 1e-12);
  }
}

TEST_F(TinyBench, ReportEmbedsAndCopiesTheSheets) {
  ReportOptions o;
  o.out_dir = (*dir / "report_sheets").string();
  o.gnuplot = "false";
  o.sheets_dir = (*dir / "sheets").string();
  const ReportResult r = write_report(*rows, o);
  std::ifstream in(r.markdown);
  std::stringstream page;
  page << in.rdbuf();
  EXPECT_NE(page.str().find("## Images"), std::string::npos);
  ASSERT_EQ(r.sheets.size(), 2u);
  for (const std::string& source : result->sheets) {
    const std::string name = fs::path(source).filename().string();
    EXPECT_NE(page.str().find("](sheets/" + name + ")"), std::string::npos) << name;
    const fs::path copy = fs::path(o.out_dir) / "sheets" / name;
    ASSERT_TRUE(fs::exists(copy)) << copy;
    EXPECT_EQ(fs::file_size(copy), fs::file_size(source));
  }
  // Without sheets there is no Images section rather than broken links.
  o.out_dir = (*dir / "report_no_sheets").string();
  o.sheets_dir = (*dir / "nowhere").string();
  const ReportResult bare = write_report(*rows, o);
  std::ifstream in2(bare.markdown);
  std::stringstream page2;
  page2 << in2.rdbuf();
  EXPECT_EQ(page2.str().find("## Images"), std::string::npos);
  EXPECT_TRUE(bare.sheets.empty());
}

TEST_F(TinyBench, ReportStatesBothTargetsWithTheirScenes) {
  // The full preset's target rows, imitated by relabelled test rows with distinct times.
  std::vector<BenchRow> with_targets = *rows;
  const char* sweeps[] = {"target", "target_closeup"};
  for (int k = 0; k < 2; ++k) {
    BenchRow r = (*rows)[0], l = (*rows)[1];
    r.sweep = l.sweep = sweeps[k];
    r.scene = l.scene = std::string(sweeps[k]) + "_scene";
    r.total_s = 10.0 * (k + 1);
    l.total_s = 2.0;
    with_targets.push_back(r);
    with_targets.push_back(l);
  }
  ReportOptions o;
  o.out_dir = (*dir / "report_targets").string();
  o.gnuplot = "false";
  std::ifstream in(write_report(with_targets, o).markdown);
  std::stringstream page;
  page << in.rdbuf();
  const std::string text = page.str();
  const std::string answers = text.substr(0, text.find("\n## ", text.find("## The answers")));
  for (const char* expected : {"The far view: a field of", "The close-up: 16 unit",
                               "speed-up 5.00, LMM RMSE", "speed-up 10.00, LMM RMSE"})
    EXPECT_NE(answers.find(expected), std::string::npos) << expected;
  EXPECT_NE(text.find("## The far view and the close-up\n"), std::string::npos);
}

TEST_F(TinyBench, CsvRoundTrips) {
  const std::string csv = (*dir / "bench.csv").string();
  write_bench_csv(csv, *rows);
  const std::vector<BenchRow> back = read_bench_csv(csv);
  ASSERT_EQ(back.size(), rows->size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].scene, (*rows)[i].scene);
    EXPECT_EQ(back[i].method, (*rows)[i].method);
    EXPECT_EQ(back[i].triangles, (*rows)[i].triangles);
    EXPECT_NEAR(back[i].total_s, (*rows)[i].total_s, 1e-5 * (*rows)[i].total_s + 1e-9);
    EXPECT_NEAR(back[i].rmse, (*rows)[i].rmse, 1e-5 * (*rows)[i].rmse);
    EXPECT_EQ(std::isfinite(back[i].psnr_db), std::isfinite((*rows)[i].psnr_db));
  }
  std::ofstream(csv, std::ios::app) << "lights,x,rrta,straight,1,2\n";
  EXPECT_THROW(read_bench_csv(csv), Error);
}

TEST_F(TinyBench, ReportWritesThePageAndThePlots) {
  ReportOptions o;
  o.out_dir = (*dir / "report").string();
  o.source = "the test preset";
  const ReportResult r = write_report(*rows, o);
  std::ifstream in(r.markdown);
  std::stringstream page;
  page << in.rdbuf();
  const std::string text = page.str();
  for (const char* section :
       {"## The answers", "## Time against the number of lights (straight shadows)",
        "## Time against the number of lights (refracted shadows)", "## Time against triangles",
        "## Time against resolution", "## LMM's error against time"})
    EXPECT_NE(text.find(section), std::string::npos) << section;
  EXPECT_NE(text.find("| 4 |"), std::string::npos);  // the 4-light row
  if (!on_path("gnuplot"))
    GTEST_SKIP() << "gnuplot is not installed (scripts/install_deps.sh installs gnuplot-nox)";
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  // lights, lights_refracted, triangles, resolution, frontier, one comparison, two crossover maps
  ASSERT_EQ(r.plots.size(), 16u);
  for (const std::string& p : r.plots) {
    EXPECT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 1000u) << p;
    EXPECT_NE(text.find(fs::path(p).stem().string() + ".svg"), std::string::npos);
  }
}

TEST_F(TinyBench, ReportWithoutGnuplotWarnsAndKeepsThePlotScripts) {
  ReportOptions o;
  o.out_dir = (*dir / "report_no_gnuplot").string();
  o.gnuplot = "lmm-test-no-such-gnuplot";
  const ReportResult r = write_report(*rows, o);
  EXPECT_TRUE(r.plots.empty());
  ASSERT_EQ(r.warnings.size(), 8u);  // one per plot
  for (const std::string& w : r.warnings) {
    EXPECT_NE(w.find("cannot run 'lmm-test-no-such-gnuplot'"), std::string::npos) << w;
    EXPECT_NE(w.find("install gnuplot-nox"), std::string::npos) << w;
  }
  const fs::path plots = fs::path(o.out_dir) / "plots";
  EXPECT_TRUE(fs::exists(plots / "lights.gp"));  // for drawing later, by hand
  EXPECT_FALSE(fs::exists(plots / "lights.log"));
}

TEST_F(TinyBench, ReportComparesWithTheRawEmbreeLimit) {
  ReportOptions o;
  o.out_dir = (*dir / "report_limits").string();
  o.gnuplot = "false";  // no plots needed here
  const BenchRow& rrta = (*rows)[0];
  o.limits = {{rrta.scene, "primary", "rtcIntersect1", 10.0},
              {rrta.scene, "shadow", "rtcOccluded1", 5.0},
              {rrta.scene, "segment", "rtcOccluded1", 20.0}};
  const ReportResult r = write_report(*rows, o);
  EXPECT_EQ(r.plots.size(), 0u);
  EXPECT_FALSE(r.warnings.empty());  // the plots that gnuplot "false" did not draw
  std::ifstream in(r.markdown);
  std::stringstream page;
  page << in.rdbuf();
  const double raw = double(rrta.intersect_rays) / 10e6 + double(rrta.shadow_rays) / 5e6 +
                     double(rrta.segments) / 20e6;
  const std::string expected = fmt::format("takes {:.2f}x the time", rrta.render_s / raw);
  EXPECT_NE(page.str().find("## Against the raw Embree limit"), std::string::npos);
  EXPECT_NE(page.str().find(expected), std::string::npos) << expected;
  const std::string csv = (*dir / "limits.csv").string();
  write_limits_csv(csv, {{"s", "shadow+kt", "rtcOccluded1M incoherent, M=256, kt filter", 3.5}});
  const std::vector<BenchLimit> back = read_limits_csv(csv);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].method, "rtcOccluded1M incoherent, M=256, kt filter");
  EXPECT_EQ(back[0].mrays_per_s, 3.5);
}

TEST(BenchReport, FittedExponentRecoversPowerLaws) {
  std::vector<double> x, y;
  for (double v : {1e3, 1e4, 1e5, 1e6}) {
    x.push_back(v);
    y.push_back(3.0 * std::pow(v, 0.37));
  }
  EXPECT_NEAR(fitted_exponent(x, y), 0.37, 1e-12);
  EXPECT_TRUE(std::isnan(fitted_exponent({1.0}, {2.0})));
  EXPECT_TRUE(std::isnan(fitted_exponent({0.0, -1.0}, {1.0, 2.0})));
}

TEST(BenchRunner, BadOptionsAreUsageErrors) {
  EXPECT_THROW(parse_bench_preset("medium"), UsageError);
  BenchOptions o;
  o.sweeps = {"lights", "colours"};
  EXPECT_THROW(run_bench(o), UsageError);
  EXPECT_THROW(write_report({}, {}), UsageError);
}

}  // namespace
}  // namespace lmm
