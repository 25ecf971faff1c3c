// The overlay's text is the same however many compositors and figures the process made before,
// and whichever thread draws it: a face freed while cairo still cached it garbled labels in one
// video of seven (issue 11). Exact byte comparison against the first drawing.
#include "imuposer/figures/compositor.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "fixed_results.h"
#include "imuposer/figures/figures.h"
#include "imuposer/scoring/results.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;

Image labelled(const std::string& combo, int w, int h) {
  Image im(w, h, 3);
  std::fill(im.pixels.begin(), im.pixels.end(), 255);
  FrameOverlay o;
  o.combination = combo;
  o.devices = parse_location_set(combo);
  o.frame = 3;
  o.frames = 10;
  o.mpjve_cm = 12.3;
  o.mpjpe_cm = 9.8;
  Compositor(w, h).draw(im, o);
  return im;
}

TEST(Compositor, LabelsStayTheSameAcrossManyCompositorsFiguresAndThreads) {
  const std::vector<std::string> combos = {"lw_rw_rp", "h", "lw", "lp_rp", "rw_h"};
  std::vector<Image> first;
  for (const std::string& c : combos) first.push_back(labelled(c, 640, 360));
  const fs::path dir = test::scratch_dir() / "figures";
  const EvalResults results = test::fixed_results();
  const auto check_round = [&](int round) {
    for (std::size_t k = 0; k < combos.size(); ++k) {
      labelled(combos[k], 320 + 16 * (round % 5), 180 + 8 * (round % 3));  // other sizes between
      const Image again = labelled(combos[k], 640, 360);
      ASSERT_EQ(again.pixels, first[k].pixels) << combos[k] << " differs in round " << round;
    }
  };
  for (int round = 0; round < 12; ++round) {
    check_round(round);
    if (round % 4 == 0) write_figures({{"r", results}}, (dir / std::to_string(round)).string());
  }
  // Two threads drawing at once, as the report's drawing thread does beside figure writing.
  std::thread other([&] {
    for (int round = 0; round < 6; ++round) check_round(100 + round);
  });
  for (int round = 0; round < 6; ++round) check_round(200 + round);
  other.join();
}

}  // namespace
}  // namespace imuposer
