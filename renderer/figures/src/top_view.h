// Top views of root paths (issue 31), one drawing for the world mode's video inset (compositor.cpp) and the
// report's trajectories figure (figures.cpp). Internal to the figures library.
#pragma once
#include <Eigen/Core>
#include <cairo.h>

#include <vector>

#include "imuposer/gl/colour_map.h"

namespace imuposer {

// Metres (x, z) → pixels in a square: as the front view's camera sees the floor from above (+X right, +Z down).
struct TopView {
  Eigen::Vector2d centre_px, mid_m;
  double px_per_m = 1, size_px = 1;
  Eigen::Vector2d at(const Eigen::Vector2d& q) const { return centre_px + (q - mid_m) * px_per_m; }
  double span_m() const { return size_px / px_per_m; }  // the square's width in metres
};

// The square of `size` pixels with its top-left corner at (x0, y0), fitting every path of `paths` (and at least
// 1 m) inside `pad` pixels of its edges.
TopView fit_top_view(const std::vector<const std::vector<Eigen::Vector2d>*>& paths, double x0, double y0, double size,
                     double pad);

struct PathWidths {
  double truth = 2, casing = 3.6, predicted = 2.2;
};

// Frames 0 … `last` of the truth's path (grey `truth_rgb`) and of the prediction's, coloured per segment by its
// distance from the truth's same frame through `map` over 0 … max_m metres, on a dark casing (so the map's white
// low end shows). Round caps.
void draw_path_pair(cairo_t* cr, const TopView& view, const std::vector<Eigen::Vector2d>& truth,
                    const std::vector<Eigen::Vector2d>& predicted, int last, ColourMap map, double max_m,
                    const PathWidths& widths, const Eigen::Vector3d& truth_rgb);

// A polyline through frames 0 … last of `path`, stroked in the current source and width.
void stroke_path(cairo_t* cr, const TopView& view, const std::vector<Eigen::Vector2d>& path, int last);

}  // namespace imuposer
