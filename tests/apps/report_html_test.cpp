// The HTML report's parts that need no browser: the Markdown subset it converts and the RGBE
// encoding its viewer decodes (the browser's decoding is checked by html_report_test.sh).

#include "apps/bench/report_html.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/image_io.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

TEST(ReportHtml, MarkdownTablesListsAndInlineMarkup) {
  const std::string html = markdown_to_html(
      "# Measured <results>\n\nA **bold** `a<b` [link](notes.md) and ![plot](plots/x.svg).\n"
      "second line\n\n- one\n  - nested\n- two\n\n| a | b |\n|---|---|\n| 1 | 2 & 3 |\n");
  EXPECT_NE(html.find("<h1 id=\"measured-results-\">Measured &lt;results&gt;</h1>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<strong>bold</strong>"), std::string::npos);
  EXPECT_NE(html.find("<code>a&lt;b</code>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"notes.md\">link</a>"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"plots/x.svg\" alt=\"plot\">"), std::string::npos);
  EXPECT_NE(html.find("and <img src=\"plots/x.svg\" alt=\"plot\">. second line</p>"),
            std::string::npos);  // a paragraph's lines join
  EXPECT_NE(html.find("<ul><li>one<ul><li>nested</li></ul></li><li>two</li></ul>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<tr><th>a</th><th>b</th></tr>\n<tr><td>1</td><td>2 &amp; 3</td></tr>"),
            std::string::npos)
      << html;
  EXPECT_EQ(html.find("---"), std::string::npos);  // the separator row is not a row
}

TEST(ReportHtml, RgbeKeepsAboutEightBitsOfTheLargestComponent) {
  for (const std::array<float, 3> v : std::vector<std::array<float, 3>>{
           {1.0f, 0.5f, 0.25f}, {90.0f, 3.0f, 0.001f}, {1e-4f, 2e-4f, 4e-4f}, {1e6f, 0.0f, 7.0f}}) {
    const std::array<float, 3> back = from_rgbe(to_rgbe(v[0], v[1], v[2]));
    const float largest = std::max({v[0], v[1], v[2]});
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], v[k], largest / 256.0f) << v[k];
  }
  EXPECT_EQ(to_rgbe(0, 0, 0)[3], 0);
  EXPECT_EQ(from_rgbe(to_rgbe(-1.0f, NAN, INFINITY))[0], 0.0f);  // no NaN reaches the page
}

TEST(ReportHtml, ViewerPairsEachReferenceWithItsRendersAndShrinksWideOnes) {
  const fs::path dir = fs::path(LMM_BINARY_DIR) / "report_html_test" / "images";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Image wide(1300, 4), alone(8, 8);
  wide.set_rgb(0, 0, {3, 3, 3});
  write_exr(dir / "a_rrta.exr", wide);
  write_exr(dir / "a_lmm.exr", wide);
  write_exr(dir / "b_rrta.exr", alone);  // no LMM render: nothing to flip between
  const std::vector<ViewerConfig> configs = viewer_configs(dir, 640);
  ASSERT_EQ(configs.size(), 1u);
  EXPECT_EQ(configs[0].name, "a");
  ASSERT_EQ(configs[0].layers.size(), 2u);
  EXPECT_EQ(configs[0].layers[0].name, "RRTA");
  EXPECT_EQ(configs[0].layers[0].image.width(), 434);  // 1300 / 3, rounded up
  EXPECT_NEAR(configs[0].layers[0].image.rgb(0, 0).r, 3.0 / 9.0, 1e-6);  // a 3x3 box mean

  const std::string index = write_html_report("# T\n", configs, dir.parent_path() / "page");
  EXPECT_TRUE(fs::exists(index));
  std::ifstream in(dir.parent_path() / "page" / "viewer" / "images.js");
  const std::string js((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t uris = 0;
  for (size_t at = js.find("data:image/png;base64,"); at != std::string::npos;
       at = js.find("data:image/png;base64,", at + 1))
    ++uris;
  EXPECT_EQ(uris, 3u);  // the probe and the two renders
  EXPECT_NE(js.find("{name: \"a\", title: \"a\", width: 434, height: 2"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir.parent_path() / "page" / "viewer" / "viewer.js"));
}

}  // namespace
}  // namespace lmm
