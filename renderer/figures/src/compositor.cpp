#include "imuposer/figures/compositor.h"

#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "imuposer/core/error.h"
#include "overlay_font.h"
#include "top_view.h"

namespace imuposer {

double overlay_unit(int height) {
  const double r = height / 720.0;
  return r >= 1 ? r : std::pow(r, 0.6);
}

LocationSet overlay_devices(const std::string& combination) {
  try {
    return parse_location_set(combination);
  } catch (const InputError&) {
    return {};
  }
}

const char* overlay_font_path() {
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

struct Compositor::Impl {
  int width = 0, height = 0;
  std::vector<std::uint8_t> bgra;  // cairo's ARGB32 (B, G, R, A bytes on little-endian)
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;

  ~Impl() {
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
  }

  double unit() const { return overlay_unit(height); }

  void text(const std::string& s, double x, double y, double size, double r, double g, double b, double align = 0.0) {
    cairo_set_font_size(cr, size * unit());
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.c_str(), &e);
    cairo_move_to(cr, x - align * e.x_advance, y);
    cairo_set_source_rgb(cr, r, g, b);
    cairo_show_text(cr, s.c_str());
  }

  // A stick figure facing the viewer (its left on the right), dots at the 5 locations.
  void pictogram(double x, double y, double s, LocationSet devices) {
    cairo_set_line_width(cr, 2.0 * unit());
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y + 0.12 * s, 0.09 * s, 0, 2 * M_PI);  // head
    cairo_move_to(cr, x, y + 0.21 * s);
    cairo_line_to(cr, x, y + 0.55 * s);  // spine
    cairo_move_to(cr, x - 0.25 * s, y + 0.50 * s);
    cairo_line_to(cr, x - 0.18 * s, y + 0.27 * s);
    cairo_line_to(cr, x + 0.18 * s, y + 0.27 * s);
    cairo_line_to(cr, x + 0.25 * s, y + 0.50 * s);  // arms
    cairo_move_to(cr, x - 0.12 * s, y + 0.95 * s);
    cairo_line_to(cr, x - 0.08 * s, y + 0.55 * s);
    cairo_line_to(cr, x + 0.08 * s, y + 0.55 * s);
    cairo_line_to(cr, x + 0.12 * s, y + 0.95 * s);  // legs
    cairo_stroke(cr);
    struct Dot {
      Location l;
      double dx, dy;
    };
    // The body's left (lw, lp) is on the viewer's right.
    const Dot dots[] = {{Location::lw, 0.25, 0.50},
                        {Location::rw, -0.25, 0.50},
                        {Location::lp, 0.10, 0.62},
                        {Location::rp, -0.10, 0.62},
                        {Location::h, 0.0, 0.12}};
    for (const Dot& d : dots) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, x + d.dx * s, y + d.dy * s, 0.055 * s, 0, 2 * M_PI);
      if (devices.has(d.l)) {
        cairo_set_source_rgb(cr, 0.85, 0.10, 0.10);
        cairo_fill_preserve(cr);
      } else {
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_fill_preserve(cr);
      }
      cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
      cairo_set_line_width(cr, 1.5 * unit());
      cairo_stroke(cr);
    }
  }

  // The world mode's path inset (FrameOverlay): a `size`-pixel square whose bottom-right corner is (right, bottom).
  void path_inset(const FrameOverlay& o, double right, double bottom, double size) {
    const double x0 = right - size, y0 = bottom - size, pad = 0.08 * size;
    cairo_save(cr);
    cairo_rectangle(cr, x0, y0, size, size);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0.6, 0.6, 0.62, 1);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    const TopView view = fit_top_view({&o.truth_path, &o.predicted_path}, x0, y0, size, pad);
    const int last = std::min<int>(o.frame, static_cast<int>(o.truth_path.size()) - 1);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_width(cr, 2 * unit());
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.86);  // the truth's whole path, lighter
    stroke_path(cr, view, o.truth_path, static_cast<int>(o.truth_path.size()) - 1);
    draw_path_pair(cr, view, o.truth_path, o.predicted_path, last, o.colour_map, o.path_error_max_m,
                   {2 * unit(), 4.5 * unit(), 3 * unit()}, {0.45, 0.45, 0.47});
    if (last >= 0) {
      const Eigen::Vector2d t = view.at(o.truth_path[static_cast<std::size_t>(last)]);
      cairo_set_source_rgb(cr, 0.3, 0.3, 0.32);
      cairo_arc(cr, t.x(), t.y(), 4 * unit(), 0, 2 * M_PI);
      cairo_fill(cr);
      if (last < static_cast<int>(o.predicted_path.size())) {
        const Eigen::Vector2d p = view.at(o.predicted_path[static_cast<std::size_t>(last)]);
        cairo_set_source_rgb(cr, 0.75, 0.1, 0.1);
        cairo_arc(cr, p.x(), p.y(), 4 * unit(), 0, 2 * M_PI);
        cairo_fill(cr);
      }
    }
    cairo_restore(cr);
    char scale[64];
    std::snprintf(scale, sizeof scale, "top view, %.1f m across", view.span_m());
    text(scale, right - 0.5 * size, y0 - 6 * unit(), 13, 0.3, 0.3, 0.33, 0.5);
  }

  void colour_bar(const ColourBar& b) {
    const double u = unit(), bar_w = 16 * u, x = b.right - 70 * u, y = b.top, bar_h = b.height;
    cairo_pattern_t* grad = cairo_pattern_create_linear(0, y + bar_h, 0, y);
    for (int k = 0; k <= 16; ++k) {
      const Eigen::Vector3f c = map_colour(b.map, k / 16.0, 0.0, 1.0);
      cairo_pattern_add_color_stop_rgb(grad, k / 16.0, c.x(), c.y(), c.z());
    }
    cairo_rectangle(cr, x, y, bar_w, bar_h);
    cairo_set_source(cr, grad);
    cairo_fill_preserve(cr);
    cairo_pattern_destroy(grad);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
    cairo_set_line_width(cr, 1.0 * u);
    cairo_stroke(cr);
    for (int k = 0; k <= 4; ++k) {
      const double v = b.lo + (b.hi - b.lo) * k / 4.0, ty = y + bar_h * (1 - k / 4.0);
      char label[32];
      std::snprintf(label, sizeof label, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
      cairo_move_to(cr, x + bar_w, ty);
      cairo_line_to(cr, x + bar_w + 4 * u, ty);
      cairo_stroke(cr);
      text(label, x + bar_w + 7 * u, ty + 5 * u, 14, 0.2, 0.2, 0.22);
    }
    text(b.caption, x + bar_w / 2, y - 12 * u, 14, 0.2, 0.2, 0.22, 0.5);
  }
};

Compositor::Compositor(int width, int height) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  cairo_font_face_t* font = overlay_font_face();
  m.bgra.assign(static_cast<std::size_t>(width) * height * 4, 0);
  const int stride = cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, width);
  if (stride != 4 * width) throw std::invalid_argument("Compositor: unexpected cairo stride");
  m.surface = cairo_image_surface_create_for_data(m.bgra.data(), CAIRO_FORMAT_ARGB32, width, height, stride);
  m.cr = cairo_create(m.surface);
  cairo_set_font_face(m.cr, font);
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_SLIGHT);
  cairo_set_font_options(m.cr, fo);
  cairo_font_options_destroy(fo);
}

Compositor::~Compositor() = default;

void Compositor::draw(Image& image, const FrameOverlay& o) {
  Impl& m = *impl_;
  if (image.width != m.width || image.height != m.height || (image.channels != 3 && image.channels != 4))
    throw std::invalid_argument("Compositor::draw: image size differs");
  // In: RGB(A) → cairo's premultiplied BGRA, opaque (the frame is opaque in the video).
  const std::size_t n = static_cast<std::size_t>(m.width) * m.height;
  const int ch = image.channels;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* s = image.pixels.data() + i * ch;
    std::uint8_t* d = m.bgra.data() + i * 4;
    d[0] = s[2];
    d[1] = s[1];
    d[2] = s[0];
    d[3] = 255;
  }
  cairo_surface_mark_dirty(m.surface);
  const double u = m.unit();
  if (o.panels.empty()) {
    const int columns = static_cast<int>(o.panel_labels.size());
    for (int c = 0; c < columns; ++c)
      m.text(o.panel_labels[c], (c + 0.5) * m.width / columns, 40 * u, 24, 0.12, 0.12, 0.14, 0.5);
  }
  for (const PanelText& p : o.panels) {
    m.text(p.label, p.x + 0.5 * p.w, p.y + 34 * u, 22, 0.12, 0.12, 0.14, 0.5);
    if (!p.detail.empty()) m.text(p.detail, p.x + 0.5 * p.w, p.y + 58 * u, 16, 0.3, 0.3, 0.33, 0.5);
  }
  if (!o.combination.empty() && o.compact_devices) {
    m.pictogram(34 * u, 10 * u, 64 * u, o.devices);
  } else if (!o.combination.empty()) {
    m.pictogram(22 * u + 30 * u, 62 * u, 90 * u, o.devices);
    m.text(o.combination, 110 * u, 100 * u, 22, 0.12, 0.12, 0.14);
    m.text(std::to_string(o.devices.size()) + (o.devices.size() == 1 ? " device location" : " device locations"),
           110 * u, 126 * u, 15, 0.35, 0.35, 0.38);
  }
  if (!o.title.empty()) m.text(o.title, 22 * u, m.height - 52 * u, 20, 0.12, 0.12, 0.14);
  char line[128];
  std::snprintf(line, sizeof line, "t = %.2f s   frame %d / %d", o.time_s, o.frame + 1, o.frames);
  m.text(line, 22 * u, m.height - 24 * u, 18, 0.2, 0.2, 0.22);
  if (!std::isnan(o.mpjve_cm)) {
    std::snprintf(line, sizeof line, "MPJVE %.1f cm   MPJPE %.1f cm", o.mpjve_cm, o.mpjpe_cm);
    m.text(line, m.width - 22 * u, m.height - 24 * u, 18, 0.2, 0.2, 0.22, 1.0);
  }
  const bool inset = !o.truth_path.empty();  // the world mode's path inset sits below a shorter bar
  if (o.bars.empty())
    m.colour_bar({o.colour_map, 0, o.error_max_m, static_cast<double>(m.width), (inset ? 0.22 : 0.28) * m.height,
                  (inset ? 0.36 : 0.45) * m.height});
  for (const ColourBar& b : o.bars) m.colour_bar(b);
  if (inset) m.path_inset(o, m.width - 20 * u, m.height - 50 * u, 130 * u);
  cairo_surface_flush(m.surface);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* s = m.bgra.data() + i * 4;
    std::uint8_t* d = image.pixels.data() + i * ch;
    d[0] = s[2];
    d[1] = s[1];
    d[2] = s[0];
    if (ch == 4) d[3] = 255;
  }
}

}  // namespace imuposer
