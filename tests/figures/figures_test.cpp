// The figures against golden images (golden.h): fixed results drawn as the group and region charts,
// and a 2 × 2 sample-mesh grid of flat thumbnails with its labels and colour bar. The numbers they
// draw are checked against results.json in report_test.cpp; this checks what they look like.
#include "imuposer/figures/figures.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fixed_results.h"
#include "golden.h"
#include "imuposer/core/image_io.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;

TEST(Figures, ChartsMatchTheirGoldenImages) {
  const fs::path dir = test::scratch_dir();
  EvalResults other = test::fixed_results();
  for (auto& [name, e] : other.groups) e.mpjve_cm *= 0.8;
  write_figures({{"ours", test::fixed_results()}, {"baseline", other}}, dir.string());
  test::update_or_compare(read_png((dir / "accuracy_by_group.png").string()), "figure_accuracy_by_group");
  // Several series: a bar per method and region (figure_accuracy_by_region_methods); one: regions per group.
  test::update_or_compare(read_png((dir / "accuracy_by_region.png").string()), "figure_accuracy_by_region_methods");
  write_figures({{"ours", test::fixed_results()}}, (dir / "one").string());
  test::update_or_compare(read_png((dir / "one" / "accuracy_by_region.png").string()), "figure_accuracy_by_region");
}

// Issue 29: the methods table in the paper's Table 2 shape, from hand-made results: a row per method with the
// four metrics of its 1/2/3-device means, "-" where a method has no such mean, its own sensor sets below.
TEST(Figures, TheMethodsTableHasARowPerMethod) {
  const fs::path dir = test::scratch_dir();
  const auto errors = [](double re, double pe, double ve, double jitter) {
    return test::headline_errors(ve, pe, re, jitter);
  };
  EvalResults ours, mean, transpose;
  ours.devices = {{"1", errors(20.04, 12.34, 13.96, 0.513)}, {"2", errors(18, 11, 12.5, 0.4)}, {"3", errors(16, 10, 11, 0.3)}};
  mean.devices = {{"1", errors(30, 20, 22, 0)}, {"2", errors(30, 20, 22, 0)}, {"3", errors(30, 20, 22, 0)}};
  transpose.other_sets = {{"6imu", errors(12, 7, 8, 1.234)}};
  write_figures({{"ours", ours}, {"mean pose", mean}, {"TransPose", transpose}}, dir.string());
  std::ifstream md(dir / "methods.md"), csv(dir / "methods.csv");
  std::vector<std::string> lines, rows;
  for (std::string l; std::getline(md, l);) lines.push_back(l);
  for (std::string l; std::getline(csv, l);) rows.push_back(l);
  ASSERT_EQ(lines.size(), 9u);
  EXPECT_EQ(lines[2], "| ours | 20.0 | 12.3 | 14.0 | 0.51 | 18.0 | 11.0 | 12.5 | 0.40 | 16.0 | 10.0 | 11.0 | 0.30 |");
  EXPECT_EQ(lines[3], "| mean pose | 30.0 | 20.0 | 22.0 | 0.00 | 30.0 | 20.0 | 22.0 | 0.00 | 30.0 | 20.0 | 22.0 | 0.00 |");
  EXPECT_EQ(lines[4], "| TransPose | - | - | - | - | - | - | - | - | - | - | - | - |");
  EXPECT_EQ(lines[8], "| TransPose | 6imu | 12.0 | 7.0 | 8.0 | 1.23 |");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].substr(0, 37), "ours,20.0400,12.3400,13.9600,0.5130,1");
  EXPECT_EQ(rows[3], "TransPose,,,,,,,,,,,,");
}

// Issue 14: each figure also as PDF (what LaTeX users include): vector, its font embedded, the same
// bytes every time (a fixed creation date).
TEST(Figures, PdfsRepeatByteForByteWithTheirFontEmbedded) {
  const fs::path dir = test::scratch_dir();
  const auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  write_figures({{"ours", test::fixed_results()}}, (dir / "a").string());
  write_figures({{"ours", test::fixed_results()}}, (dir / "b").string());
  for (const char* name : {"accuracy_by_group.pdf", "accuracy_by_region.pdf"}) {
    const std::string a = slurp(dir / "a" / name);
    EXPECT_EQ(a.rfind("%PDF-1.", 0), 0u) << name;
    EXPECT_NE(a.find("DejaVuSans"), std::string::npos) << name;  // the font's subset is embedded
    EXPECT_NE(a.find("/MediaBox [ 0 0 "), std::string::npos) << name;
    EXPECT_EQ(a, slurp(dir / "b" / name)) << name;
  }
}

TEST(Figures, MeshGridMatchesItsGoldenImage) {
  const fs::path dir = test::scratch_dir();
  std::vector<std::vector<std::string>> images(2);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) {
      Image im(160, 90, 3);
      for (std::size_t i = 0; i < im.pixels.size(); i += 3) {
        im.pixels[i] = static_cast<std::uint8_t>(80 + 120 * r);
        im.pixels[i + 1] = static_cast<std::uint8_t>(80 + 120 * c);
        im.pixels[i + 2] = 200;
      }
      images[r].push_back((dir / ("t" + std::to_string(r) + std::to_string(c) + ".png")).string());
      write_png(im, images[r].back());
    }
  write_mesh_grid({"walking, 1.5 s", "squats, 3.0 s"}, {"lw", "lw_rp_h"}, images, ColourMap::white_red, 1.0,
                  dir.string());
  const Image grid = read_png((dir / "sample_meshes.png").string());
  test::update_or_compare(grid, "figure_sample_meshes");
  EXPECT_TRUE(fs::is_regular_file(dir / "sample_meshes.pdf"));

  // image_scale: images of twice the size at 0.5 give the same cells, so the same figure size.
  const fs::path big = dir / "big";
  fs::create_directories(big);
  std::vector<std::vector<std::string>> big_images(2);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) {
      big_images[r].push_back((big / ("t" + std::to_string(r) + std::to_string(c) + ".png")).string());
      write_png(read_png(images[r][c]).resized(320, 180), big_images[r].back());
    }
  write_mesh_grid({"walking, 1.5 s", "squats, 3.0 s"}, {"lw", "lw_rp_h"}, big_images, ColourMap::white_red, 1.0,
                  big.string(), 0.5);
  const Image scaled = read_png((big / "sample_meshes.png").string());
  EXPECT_EQ(scaled.width, grid.width);
  EXPECT_EQ(scaled.height, grid.height);
  // Uniform images scaled keep their colour: the two figures look the same but for a pixel or two at
  // each cell's edge, where the scaled image is filtered against the background (1.2 % measured).
  EXPECT_LT(compare_images(scaled, grid, 8).fraction, 0.02);
}

}  // namespace
}  // namespace imuposer

namespace imuposer {
namespace {

TEST(Figures, TheRegionFigureHasASeriesPerMethod) {
  // Two methods: per region a bar each, the mean of the method's combinations (equal weight).
  const auto with_regions = [](double arms, double legs) {
    PoseErrors e = test::headline_errors(10, 8, 12, 0.5);
    e.region_mpjve_cm = {{"arms", arms}, {"legs", legs}, {"torso", 3}, {"head", 4}};
    return e;
  };
  EvalResults a, b;
  a.combinations = {{"lw", with_regions(10, 6)}, {"lw_rp_h", with_regions(6, 4)}};
  b.combinations = {{"lw", with_regions(20, 9)}};
  const std::vector<std::vector<double>> v = region_figure_values({{"a", a}, {"b", b}});
  ASSERT_EQ(v.size(), 2u);
  ASSERT_EQ(v[0].size(), 4u);
  EXPECT_DOUBLE_EQ(v[0][0], 8.0);   // arms: (10 + 6) / 2
  EXPECT_DOUBLE_EQ(v[0][1], 5.0);   // legs
  EXPECT_DOUBLE_EQ(v[1][0], 20.0);
  EXPECT_DOUBLE_EQ(v[1][3], 4.0);   // head
}

}  // namespace
}  // namespace imuposer
