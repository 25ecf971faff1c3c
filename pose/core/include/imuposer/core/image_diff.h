// Image comparison for regression images: how many pixels differ by more than a threshold.
#pragma once
#include "imuposer/core/image.h"

namespace imuposer {

struct ImageDiffTolerance {
  int threshold = 24;           // a pixel differs when some channel differs by more than this (0–255)
  double max_fraction = 0.002;  // images match when at most this fraction of pixels differ
};

struct ImageDiff {
  double fraction = 0;  // share of pixels that differ
  int largest = 0;      // largest channel difference anywhere (0–255)
  long differing = 0;   // number of differing pixels
  bool within(const ImageDiffTolerance& t) const { return fraction <= t.max_fraction; }
};

// `a` and `b` must have the same size (channel counts may differ: a missing alpha counts as 255).
// Throws std::invalid_argument on a size mismatch.
ImageDiff compare_images(const Image& a, const Image& b, int threshold);

// A picture of the differences: `a` dimmed to grey, differing pixels red (brighter = larger).
Image difference_image(const Image& a, const Image& b, int threshold);

}  // namespace imuposer
