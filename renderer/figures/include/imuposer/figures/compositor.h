// The overlay of a comparison frame, drawn with cairo in DejaVu Sans (FreeType, anti-aliased) over a
// rendered image: a label over each panel column, the combination's name with a body pictogram
// marking which of the 5 locations carry a device, time and frame, this frame's MPJVE and MPJPE, and
// a colour bar of the error map with its units, and the sequence's title. Sizes scale with the image
// height: in proportion from 720p up, more slowly below it (as height^0.6), so that a 360p video's text
// stays about 9 px or more.
#pragma once
#include <Eigen/Core>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "imuposer/core/image.h"
#include "imuposer/gl/colour_map.h"
#include "imuposer/imu/device_model.h"

namespace imuposer {

// A panel's text: `label` centred over the panel whose left edge is `x` and top `y` (pixels), `w` wide, and
// below it an optional `detail` line (e.g. the method's per-frame MPJVE).
struct PanelText {
  double x = 0, y = 0, w = 0;
  std::string label, detail;
};

// A vertical colour bar of `map` over [lo, hi] (lo at the bottom), its right edge (with labels) at `right`,
// from `top` down `height` pixels, `caption` above it.
struct ColourBar {
  ColourMap map = ColourMap::white_red;
  double lo = 0, hi = 0.5;
  double right = 0, top = 0, height = 0;
  std::string caption = "error (m)";
};

struct FrameOverlay {
  std::vector<std::string> panel_labels = {"Ground truth",
                                           "Prediction (vertex error)"};  // one per column, left to right
  std::string combination;                                                // e.g. "lw_rp_h"; empty: no name or pictogram
  std::string title;                                                      // the sequence's name, bottom left; empty: none
  LocationSet devices;                                                    // lit in the pictogram
  int frame = 0, frames = 0;                                              // 0-based frame of `frames`
  double time_s = 0;
  double mpjve_cm = NAN, mpjpe_cm = NAN;  // NaN: not shown
  ColourMap colour_map = ColourMap::white_red;
  double error_max_m = 0.5;  // the colour bar spans 0 … this
  std::vector<PanelText> panels;  // non-empty: these instead of panel_labels (grids of panels)
  bool compact_devices = false;   // the pictogram alone, small, in the top-left corner (the name is elsewhere)
  std::vector<ColourBar> bars;    // non-empty: these instead of the one error bar at the right edge
  // World mode (issue 31): a top view of the root's path in the bottom-right corner, below the colour bar (which
  // is shorter then; +X right, +Z down, as the front view's camera sees the floor), scaled to both paths: the truth's
  // whole path in light grey, its part up to `frame` darker, the prediction's part up to `frame` coloured by its
  // distance from the truth (colour_map over 0 … path_error_max_m), a dot at each current position. Per frame (x, z)
  // metres; empty: no inset.
  std::vector<Eigen::Vector2d> truth_path, predicted_path;
  double path_error_max_m = 1.0;
};

class Compositor {
 public:
  // For images of width × height. Throws InputError when the font (fonts-dejavu-core) is missing.
  Compositor(int width, int height);
  ~Compositor();
  Compositor(const Compositor&) = delete;
  Compositor& operator=(const Compositor&) = delete;

  // Draws `overlay` onto `image` (RGB or RGBA, width × height) in place.
  void draw(Image& image, const FrameOverlay& overlay);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The overlay's size unit for an image `height` pixels high (1 at 720p; see the header): what every length of
// the overlay is a multiple of.
double overlay_unit(int height);

// The locations a combination name lights in the pictogram; none when `combination` names no location set.
LocationSet overlay_devices(const std::string& combination);

// The font file the overlay uses (DejaVu Sans from fonts-dejavu-core).
const char* overlay_font_path();

}  // namespace imuposer
