#include "top_view.h"

#include <algorithm>
#include <cmath>

namespace imuposer {

TopView fit_top_view(const std::vector<const std::vector<Eigen::Vector2d>*>& paths, double x0, double y0, double size,
                     double pad) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(HUGE_VAL), hi = Eigen::Vector2d::Constant(-HUGE_VAL);
  for (const auto* path : paths)
    for (const Eigen::Vector2d& q : *path) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  if (!(lo.x() <= hi.x())) lo = hi = Eigen::Vector2d::Zero();  // no points
  TopView v;
  v.size_px = size;
  v.centre_px = Eigen::Vector2d(x0 + 0.5 * size, y0 + 0.5 * size);
  v.mid_m = 0.5 * (lo + hi);
  v.px_per_m = (size - 2 * pad) / std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1.0});
  return v;
}

void stroke_path(cairo_t* cr, const TopView& view, const std::vector<Eigen::Vector2d>& path, int last) {
  for (int f = 0; f <= last && f < static_cast<int>(path.size()); ++f) {
    const Eigen::Vector2d q = view.at(path[static_cast<std::size_t>(f)]);
    if (f == 0)
      cairo_move_to(cr, q.x(), q.y());
    else
      cairo_line_to(cr, q.x(), q.y());
  }
  cairo_stroke(cr);
}

void draw_path_pair(cairo_t* cr, const TopView& view, const std::vector<Eigen::Vector2d>& truth,
                    const std::vector<Eigen::Vector2d>& predicted, int last, ColourMap map, double max_m,
                    const PathWidths& widths, const Eigen::Vector3d& truth_rgb) {
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_width(cr, widths.truth);
  cairo_set_source_rgb(cr, truth_rgb.x(), truth_rgb.y(), truth_rgb.z());
  stroke_path(cr, view, truth, last);
  cairo_set_line_width(cr, widths.casing);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.3);
  stroke_path(cr, view, predicted, last);
  cairo_set_line_width(cr, widths.predicted);
  for (int f = 1; f <= last && f < static_cast<int>(predicted.size()); ++f) {
    const auto i = static_cast<std::size_t>(f);
    const double e = i < truth.size() ? (predicted[i] - truth[i]).norm() : 0.0;
    const Eigen::Vector3f c = map_colour(map, e, 0.0, max_m);
    cairo_set_source_rgb(cr, c.x(), c.y(), c.z());
    const Eigen::Vector2d a = view.at(predicted[i - 1]), b = view.at(predicted[i]);
    cairo_move_to(cr, a.x(), a.y());
    cairo_line_to(cr, b.x(), b.y());
    cairo_stroke(cr);
  }
}

}  // namespace imuposer
