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
  test::update_or_compare(read_png((dir / "accuracy_by_region.png").string()), "figure_accuracy_by_region");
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
  test::update_or_compare(read_png((dir / "sample_meshes.png").string()), "figure_sample_meshes");
  EXPECT_TRUE(fs::is_regular_file(dir / "sample_meshes.pdf"));
}

}  // namespace
}  // namespace imuposer
