#include "imuposer/figures/figures.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>

#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/figures/compositor.h"
#include "overlay_font.h"
#include "top_view.h"

namespace imuposer {
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kRegions = {"arms", "legs", "torso", "head"};

// Series colours (colour-blind-safe Okabe–Ito).
const double kColours[][3] = {{0.0, 0.45, 0.70}, {0.90, 0.62, 0.0},  {0.0, 0.62, 0.45},
                              {0.80, 0.40, 0.0}, {0.80, 0.60, 0.70}, {0.34, 0.71, 0.91}};

// Collects cairo's stream output (SVG, PDF, PNG) in memory, to be written through the atomic writer.
cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void text(cairo_t* cr, const std::string& s, double x, double y, double size, double align = 0.0, double angle = 0.0) {
  cairo_save(cr);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -align * e.x_advance, 0);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

// The number of device locations of a group named like "wrist+pocket" (its '+'-joined parts).
int group_devices(const std::string& group) {
  return 1 + static_cast<int>(std::count(group.begin(), group.end(), '+'));
}

// A bar chart: categories along x (with `x_label` under them), `values[series][category]` (NaN: no
// bar), optional error bars (`error_note` says what they are, bottom right). Categories are
// banded by their device count (group_devices) when `bands` (group names): a line between bands, "N device(s)"
// over each.
void bar_chart(cairo_t* cr, double W, double H, const std::string& title, const std::string& y_label,
               const std::string& x_label, const std::vector<std::string>& categories,
               const std::vector<std::string>& series_labels, const std::vector<std::vector<double>>& values,
               const std::vector<std::vector<double>>& errors, const std::string& error_note, bool bands = true) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double left = 70, right = 20, top = 62, bottom = 150;
  const double pw = W - left - right, ph = H - top - bottom;
  double vmax = 0;
  for (std::size_t s = 0; s < values.size(); ++s)
    for (std::size_t c = 0; c < values[s].size(); ++c)
      if (!std::isnan(values[s][c])) vmax = std::max(vmax, values[s][c] + (errors.empty() ? 0.0 : errors[s][c]));
  const double step = vmax > 20 ? 5 : vmax > 8 ? 2 : 1;
  const double ymax = std::max(step, std::ceil(vmax / step) * step);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  text(cr, title, W / 2, 28, 16, 0.5);
  text(cr, y_label, 20, top + ph / 2, 13, 0.5, -M_PI / 2);
  cairo_set_line_width(cr, 1);
  for (double v = 0; v <= ymax + 1e-9; v += step) {
    const double y = top + ph * (1 - v / ymax);
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.9);
    cairo_move_to(cr, left, y);
    cairo_line_to(cr, left + pw, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.22);
    char label[16];
    std::snprintf(label, sizeof label, "%g", v);
    text(cr, label, left - 6, y + 4, 11, 1.0);
  }
  const double cw = pw / std::max<std::size_t>(1, categories.size());
  const std::size_t ns = std::max<std::size_t>(1, values.size());
  const double bw = cw * 0.8 / static_cast<double>(ns);
  for (std::size_t c = 0; c < categories.size(); ++c) {
    for (std::size_t s = 0; s < values.size(); ++s) {
      const double v = values[s][c];
      if (std::isnan(v)) continue;
      const double x = left + c * cw + cw * 0.1 + s * bw, y = top + ph * (1 - v / ymax);
      const double* col = kColours[s % 6];
      cairo_set_source_rgb(cr, col[0], col[1], col[2]);
      cairo_rectangle(cr, x, y, bw * 0.92, top + ph - y);
      cairo_fill(cr);
      if (!errors.empty() && errors[s][c] > 0) {
        const double e = errors[s][c], xc = x + bw * 0.46;
        const double y0 = top + ph * (1 - (v - e) / ymax), y1 = top + ph * (1 - (v + e) / ymax);
        cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
        cairo_move_to(cr, xc, y0);
        cairo_line_to(cr, xc, y1);
        cairo_move_to(cr, xc - bw * 0.2, y1);
        cairo_line_to(cr, xc + bw * 0.2, y1);
        cairo_stroke(cr);
      }
    }
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.22);
    text(cr, categories[c], left + (c + 0.5) * cw + 4, top + ph + 12, 11, 1.0, -M_PI / 4);
  }
  text(cr, x_label, left + pw / 2, H - 12, 13, 0.5);
  for (std::size_t c = 0; bands && c < categories.size();) {  // device-count bands
    std::size_t end = c;
    const int n = group_devices(categories[c]);
    while (end < categories.size() && group_devices(categories[end]) == n) ++end;
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
    text(cr, std::to_string(n) + (n == 1 ? " device" : " devices"), left + (c + end) * cw / 2, top - 8, 12, 0.5);
    if (c > 0) {
      cairo_set_source_rgb(cr, 0.6, 0.6, 0.62);
      const double dash = 4;
      cairo_set_dash(cr, &dash, 1, 0);
      cairo_move_to(cr, left + c * cw, top - 4);
      cairo_line_to(cr, left + c * cw, top + ph);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    c = end;
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.22);
  cairo_move_to(cr, left, top);
  cairo_line_to(cr, left, top + ph);
  cairo_line_to(cr, left + pw, top + ph);
  cairo_stroke(cr);
  // Legend, top right, as wide as its longest label.
  double widest = 0;
  cairo_set_font_size(cr, 12);
  for (const std::string& l : series_labels) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, l.c_str(), &e);
    widest = std::max(widest, e.x_advance);
  }
  for (std::size_t s = 0; s < series_labels.size(); ++s) {
    const double* col = kColours[s % 6];
    const double y = top + 8 + 18 * s, x = left + pw - widest - 24;
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_rectangle(cr, x, y - 10, 12, 12);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
    text(cr, series_labels[s], x + 18, y, 12);
  }
  if (!error_note.empty()) {
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
    text(cr, error_note, W - right, H - 12, 11, 1.0);  // bottom right, clear of the bars
  }
}

// Runs `draw` on a vector surface (`s`, streaming into `content`), finishes it; throws naming `path`.
void draw_vector(cairo_surface_t* s, const fs::path& path, double W, double H,
                 const std::function<void(cairo_t*, double, double)>& draw) {
  cairo_t* cr = cairo_create(s);
  cairo_set_font_face(cr, overlay_font_face());
  draw(cr, W, H);
  cairo_destroy(cr);
  cairo_surface_finish(s);
  const cairo_status_t st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  if (st != CAIRO_STATUS_SUCCESS)
    throw InputError(path.string() + ": cannot draw (" + cairo_status_to_string(st) + ")");
}

// Draws with `draw(cr, W, H)` into DIR/NAME.svg, DIR/NAME.pdf (vector, for LaTeX) and DIR/NAME.png.
void write_figure_files(const fs::path& dir, const std::string& name, double W, double H,
                        const std::function<void(cairo_t*, double, double)>& draw, std::vector<std::string>& written) {
  const fs::path svg = dir / (name + ".svg"), pdf = dir / (name + ".pdf"), png = dir / (name + ".png");
  {
    std::string content;
    draw_vector(cairo_svg_surface_create_for_stream(append_to_string, &content, W, H), svg, W, H, draw);
    // cairo numbers surfaces, images and gradients per process ("surface18432", "image57"): renumber
    // them in order of appearance, so the same figure gives the same bytes in any process.
    // Only ids and references to them (id="…", href="#…", url(#…)), never inside embedded image data.
    const std::regex counted("(id=\"|#)(surface|image|linear|radial|pattern|mask|clip)([0-9]+)");
    std::map<std::string, int> ids;
    std::string renumbered;
    auto last = content.cbegin();
    for (std::sregex_iterator m(content.begin(), content.end(), counted), end; m != end; ++m) {
      renumbered.append(last, (*m)[0].first);
      const auto [it, added] = ids.try_emplace((*m)[2].str() + (*m)[3].str(), static_cast<int>(ids.size()) + 1);
      renumbered += (*m)[1].str() + (*m)[2].str() + std::to_string(it->second);
      last = (*m)[0].second;
    }
    renumbered.append(last, content.cend());
    write_text_file(svg.string(), renumbered);
  }
  {
    std::string content;
    cairo_surface_t* s = cairo_pdf_surface_create_for_stream(append_to_string, &content, W, H);
    // A fixed creation date (cairo writes the clock's otherwise): the same figure, the same bytes.
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, "imuposer");
    draw_vector(s, pdf, W, H, draw);
    write_text_file(pdf.string(), content);
  }
  {
    cairo_surface_t* s =
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(2 * W), static_cast<int>(2 * H));
    cairo_t* cr = cairo_create(s);
    cairo_scale(cr, 2, 2);  // 2× for print
    cairo_set_font_face(cr, overlay_font_face());
    draw(cr, W, H);
    cairo_destroy(cr);
    std::string bytes;
    const cairo_status_t st = cairo_surface_write_to_png_stream(s, append_to_string, &bytes);
    cairo_surface_destroy(s);
    if (st != CAIRO_STATUS_SUCCESS)
      throw InputError(png.string() + ": cannot encode (" + cairo_status_to_string(st) + ")");
    write_text_file(png.string(), bytes);
  }
  written.push_back(svg.string());
  written.push_back(pdf.string());
  written.push_back(png.string());
}

// How far `s` advances at `size` points in the figures' font (DejaVu Sans).
double text_advance(const std::string& s, double size) {
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
  cairo_t* cr = cairo_create(scratch);
  cairo_set_font_face(cr, overlay_font_face());
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_destroy(cr);
  cairo_surface_destroy(scratch);
  return e.x_advance;
}

// A grid figure's white page, its caption at the top left and a label centred over each of its columns
// (`cell` wide from `left`, labels 12 above `top`).
void grid_header(cairo_t* cr, const std::string& caption, const std::vector<std::string>& columns, double left,
                 double cell, double top) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  text(cr, caption, 8, 22, 13);
  for (std::size_t c = 0; c < columns.size(); ++c) text(cr, columns[c], left + (c + 0.5) * cell, top - 12, 13, 0.5);
}

// A vertical colour bar of `map` over 0 … max_m metres at (bx, by), bh high, labelled at 0, ½ and 1, `caption` above.
void figure_colour_bar(cairo_t* cr, ColourMap map, double max_m, double bx, double by, double bh, const char* caption) {
  cairo_pattern_t* grad = cairo_pattern_create_linear(0, by + bh, 0, by);
  for (int s = 0; s <= 16; ++s) {
    const Eigen::Vector3f col = map_colour(map, s / 16.0, 0.0, 1.0);
    cairo_pattern_add_color_stop_rgb(grad, s / 16.0, col.x(), col.y(), col.z());
  }
  cairo_rectangle(cr, bx, by, 14, bh);
  cairo_set_source(cr, grad);
  cairo_fill(cr);
  cairo_pattern_destroy(grad);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  for (int s = 0; s <= 2; ++s) {
    char label[32];
    std::snprintf(label, sizeof label, "%.2g m", max_m * s / 2.0);
    text(cr, label, bx + 18, by + bh * (1 - s / 2.0) + 4, 11);
  }
  text(cr, caption, bx + 7, by - 8, 11, 0.5);
}

void write_text(const fs::path& path, const std::string& content, std::vector<std::string>& written) {
  write_text_file(path.string(), content);
  written.push_back(path.string());
}

std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

std::vector<std::string> figure_groups(const std::vector<FigureSeries>& series) {
  std::vector<std::string> names;
  for (const CombinationGroup& g : combination_groups())
    for (const FigureSeries& s : series)
      if (s.results.groups.count(g.name)) {
        names.push_back(g.name);
        break;
      }
  return names;
}

std::vector<std::vector<double>> group_figure_values(const std::vector<FigureSeries>& series) {
  const std::vector<std::string> groups = figure_groups(series);
  std::vector<std::vector<double>> v(series.size(), std::vector<double>(groups.size(), NAN));
  for (std::size_t s = 0; s < series.size(); ++s)
    for (std::size_t g = 0; g < groups.size(); ++g)
      if (const auto it = series[s].results.groups.find(groups[g]); it != series[s].results.groups.end())
        v[s][g] = it->second.mpjve_cm;
  return v;
}

std::vector<std::vector<double>> region_figure_values(const std::vector<FigureSeries>& series) {
  std::vector<std::vector<double>> v(series.size(), std::vector<double>(kRegions.size(), NAN));
  for (std::size_t s = 0; s < series.size(); ++s)
    for (std::size_t r = 0; r < kRegions.size(); ++r) {
      double sum = 0;
      int n = 0;
      for (const auto& [name, e] : series[s].results.combinations)
        if (const auto it = e.region_mpjve_cm.find(kRegions[r]); it != e.region_mpjve_cm.end()) {
          sum += it->second;
          ++n;
        }
      if (n > 0) v[s][r] = sum / n;
    }
  return v;
}

namespace {

std::string tex_escaped(const std::string& name) {
  std::string t;
  for (char ch : name) t += ch == '_' || ch == '&' || ch == '%' || ch == '#' ? std::string("\\") + ch : std::string(1, ch);
  return t;
}

// methods.md/.tex/.csv, the paper's Table 2 shape: one row per series (method), MPJRE, MPJPE, MPJVE and jitter
// for its 1-, 2- and 3-device means ("-" where a method has none); then each method's other sensor sets.
void write_methods_table(const std::vector<FigureSeries>& series, const fs::path& dir, std::vector<std::string>& written) {
  std::ostringstream md, tex, csv;
  const char* counts[] = {"1", "2", "3"};
  md << "| method";
  for (const char* n : counts)
    for (const char* m : {"MPJRE °", "MPJPE cm", "MPJVE cm", "jitter"})
      md << " | " << n << (n[0] == '1' ? " device " : " devices ") << m;
  md << " |\n|---";
  for (int k = 0; k < 12; ++k) md << "|---";
  md << "|\n";
  csv << "method";
  for (const char* n : counts)
    for (const char* m : {"mpjre_deg", "mpjpe_cm", "mpjve_cm", "jitter"}) csv << "," << n << "_device_" << m;
  csv << "\n";
  tex << "\\begin{tabular}{l" << std::string(12, 'r') << "}\n\\toprule\n";
  tex << "& \\multicolumn{4}{c}{1 device} & \\multicolumn{4}{c}{2 devices} & \\multicolumn{4}{c}{3 devices} \\\\\n";
  tex << "Method";
  for (int k = 0; k < 3; ++k) tex << " & MPJRE & MPJPE & MPJVE & Jitter";
  tex << " \\\\\n\\midrule\n";
  for (const FigureSeries& s : series) {
    md << "| " << s.label;
    csv << s.label;
    tex << tex_escaped(s.label);
    for (const char* n : counts) {
      const auto it = s.results.devices.find(n);
      for (int m = 0; m < 4; ++m) {
        std::string v = "-", c = "";
        if (it != s.results.devices.end()) {
          const PoseErrors& e = it->second;
          const double x[4] = {e.mpjre_deg, e.mpjpe_cm, e.mpjve_cm, e.jitter};
          v = fixed(x[m], m == 3 ? 2 : 1);
          c = fixed(x[m], 4);
        }
        md << " | " << v;
        csv << "," << c;
        tex << " & " << v;
      }
    }
    md << " |\n";
    csv << "\n";
    tex << " \\\\\n";
  }
  tex << "\\bottomrule\n\\end{tabular}\n";
  bool others = false;
  for (const FigureSeries& s : series) others = others || !s.results.other_sets.empty();
  if (others) {  // sensor sets of a method's own (not 1–3 of the five locations): not comparable column-wise
    md << "\n| method | sensor set | MPJRE ° | MPJPE cm | MPJVE cm | jitter |\n|---|---|---|---|---|---|\n";
    for (const FigureSeries& s : series)
      for (const auto& [set, e] : s.results.other_sets)
        md << "| " << s.label << " | " << set << " | " << fixed(e.mpjre_deg, 1) << " | " << fixed(e.mpjpe_cm, 1) << " | "
           << fixed(e.mpjve_cm, 1) << " | " << fixed(e.jitter, 2) << " |\n";
  }
  write_text(dir / "methods.md", md.str(), written);
  write_text(dir / "methods.tex", tex.str(), written);
  write_text(dir / "methods.csv", csv.str(), written);
}

}  // namespace

std::vector<std::string> write_figures(const std::vector<FigureSeries>& series, const std::string& dir_text) {
  if (series.empty()) throw InputError("no results to draw");
  const fs::path dir(dir_text);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir))
    throw InputError(dir_text + ": cannot create the folder" + (ec ? " (" + ec.message() + ")" : ""));
  overlay_font_face();  // fails early when the font is missing
  std::vector<std::string> written, labels;
  for (const FigureSeries& s : series) labels.push_back(s.label);
  const std::vector<std::string> groups = figure_groups(series);
  const std::vector<std::vector<double>> values = group_figure_values(series);
  std::vector<std::vector<double>> sds(series.size(), std::vector<double>(groups.size(), 0.0));
  for (std::size_t s = 0; s < series.size(); ++s)
    for (std::size_t g = 0; g < groups.size(); ++g)
      if (const auto it = series[s].results.groups.find(groups[g]); it != series[s].results.groups.end())
        sds[s][g] = it->second.mpjve_cm_sd;
  write_figure_files(
      dir, "accuracy_by_group", 900, 480,
      [&](cairo_t* cr, double W, double H) {
        bar_chart(cr, W, H, "MPJVE by device-location group (mean of the group's combinations)", "MPJVE (cm)",
                  "device locations (group)", groups, labels, values, sds,
                  "whiskers: ±1 SD over the group's combinations");
      },
      written);
  if (series.size() == 1) {  // regions as the series, per group
    std::vector<std::vector<double>> region(kRegions.size(), std::vector<double>(groups.size(), NAN));
    for (std::size_t r = 0; r < kRegions.size(); ++r)
      for (std::size_t g = 0; g < groups.size(); ++g)
        if (const auto it = series[0].results.groups.find(groups[g]); it != series[0].results.groups.end())
          if (const auto jt = it->second.region_mpjve_cm.find(kRegions[r]); jt != it->second.region_mpjve_cm.end())
            region[r][g] = jt->second;
    write_figure_files(
        dir, "accuracy_by_region", 900, 480,
        [&](cairo_t* cr, double W, double H) {
          bar_chart(cr, W, H, "MPJVE by body region and device-location group (" + series[0].label + ")",
                    "MPJVE (cm)", "device locations (group)", groups, kRegions, region, {}, "");
        },
        written);
  } else {  // methods as the series, per region: each the mean over its combinations (as the groups' means)
    const std::vector<std::vector<double>> region = region_figure_values(series);
    write_figure_files(
        dir, "accuracy_by_region", 900, 480,
        [&](cairo_t* cr, double W, double H) {
          bar_chart(cr, W, H, "MPJVE by body region (mean over each method's combinations)", "MPJVE (cm)",
                    "body region", kRegions, labels, region, {}, "", /*bands=*/false);
        },
        written);
  }
  // The comparison table: per series, the combinations (supported order) then the device means.
  std::ostringstream md, tex, csv;
  csv << "series,combination,mpjre_deg,mpjpe_cm,mpjve_cm,jitter\n";
  tex << "\\begin{tabular}{llrrrr}\n\\toprule\nSeries & Combination & MPJRE (\\si{\\degree}) & MPJPE (cm) & MPJVE (cm) "
         "& Jitter ($10^2$\\,m/s$^3$) \\\\\n\\midrule\n";
  md << "| series | combination | MPJRE ° | MPJPE cm | MPJVE cm | jitter 10² m/s³ |\n|---|---|---|---|---|---|\n";
  for (const FigureSeries& s : series) {
    std::vector<std::pair<std::string, const PoseErrors*>> rows;
    for (const LocationSet& c : supported_combinations())
      if (const auto it = s.results.combinations.find(c.name()); it != s.results.combinations.end())
        rows.emplace_back(c.name(), &it->second);
    for (const auto& [n, e] : s.results.devices) rows.emplace_back(n + (n == "1" ? " device" : " devices"), &e);
    for (const auto& [n, e] : s.results.other_sets) rows.emplace_back(n, &e);  // a method's own sensor set
    for (const auto& [name, e] : rows) {
      const std::string tex_name = tex_escaped(name);
      md << "| " << s.label << " | " << name << " | " << fixed(e->mpjre_deg, 1) << " | " << fixed(e->mpjpe_cm, 1)
         << " | " << fixed(e->mpjve_cm, 1) << " | " << fixed(e->jitter, 2) << " |\n";
      tex << s.label << " & " << tex_name << " & " << fixed(e->mpjre_deg, 1) << " & " << fixed(e->mpjpe_cm, 1) << " & "
          << fixed(e->mpjve_cm, 1) << " & " << fixed(e->jitter, 2) << " \\\\\n";
      csv << s.label << "," << name << "," << fixed(e->mpjre_deg, 4) << "," << fixed(e->mpjpe_cm, 4) << ","
          << fixed(e->mpjve_cm, 4) << "," << fixed(e->jitter, 4) << "\n";
    }
  }
  tex << "\\bottomrule\n\\end{tabular}\n";
  write_text(dir / "table.md", md.str(), written);
  write_text(dir / "table.tex", tex.str(), written);
  write_text(dir / "table.csv", csv.str(), written);
  write_methods_table(series, dir, written);
  return written;
}

std::vector<std::string> write_mesh_grid(const std::vector<std::string>& rows, const std::vector<std::string>& columns,
                                         const std::vector<std::vector<std::string>>& images, ColourMap map,
                                         double max_m, const std::string& dir, double image_scale) {
  overlay_font_face();  // fails early (before loading images) when the font is missing
  std::vector<cairo_surface_t*> loaded;
  double cell_w = 320, cell_h = 180;
  for (const auto& row : images)
    for (const std::string& f : row) {
      cairo_surface_t* img = cairo_image_surface_create_from_png(f.c_str());
      if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
        for (cairo_surface_t* l : loaded) cairo_surface_destroy(l);
        cairo_surface_destroy(img);
        throw InputError(f + ": cannot read the image");
      }
      cell_w = image_scale * cairo_image_surface_get_width(img);
      cell_h = image_scale * cairo_image_surface_get_height(img);
      loaded.push_back(img);
    }
  // The left margin fits the longest row label; the width, at least the caption.
  const std::string caption = "Each cell: ground truth (left) | prediction coloured by its vertex error (right)";
  double left = 40;
  for (const std::string& r : rows) left = std::max(left, text_advance(r, 13) + 20);
  const double caption_w = text_advance(caption, 13) + 16;
  const double top = 62, bar = 80;
  const double W = std::max(caption_w, left + columns.size() * cell_w + bar), H = top + rows.size() * cell_h + 10;
  std::vector<std::string> written;
  try {
    write_figure_files(
        dir, "sample_meshes", W, H,
        [&](cairo_t* cr, double, double) {
          grid_header(cr, caption, columns, left, cell_w, top);
          std::size_t k = 0;
          for (std::size_t r = 0; r < rows.size(); ++r) {
            cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
            text(cr, rows[r], 8, top + r * cell_h + cell_h / 2, 13);
            for (std::size_t c = 0; c < images[r].size(); ++c) {
              cairo_save(cr);
              cairo_translate(cr, left + c * cell_w, top + r * cell_h);
              cairo_scale(cr, image_scale, image_scale);
              cairo_set_source_surface(cr, loaded[k++], 0, 0);
              cairo_paint(cr);
              cairo_restore(cr);
            }
          }
          figure_colour_bar(cr, map, max_m, left + columns.size() * cell_w + 20, top,
                            std::max(40.0, rows.size() * cell_h - 20), "vertex error");
        },
        written);
  } catch (...) {
    for (cairo_surface_t* l : loaded) cairo_surface_destroy(l);
    throw;
  }
  for (cairo_surface_t* l : loaded) cairo_surface_destroy(l);
  return written;
}

std::vector<std::string> write_trajectory_figure(const std::vector<std::string>& rows,
                                                 const std::vector<std::string>& columns,
                                                 const std::vector<std::vector<PathPair>>& paths, ColourMap map,
                                                 double max_m, const std::string& dir) {
  overlay_font_face();
  const double cell = 170, left = 150, top = 62, bar = 80;
  const std::string caption =
      "Top view of the root's path: ground truth (grey) | prediction (coloured by its distance "
      "from the truth), from the truth's start";
  const double W = std::max(left + columns.size() * cell + bar, text_advance(caption, 13) + 16),
               H = top + rows.size() * cell + 10;
  std::vector<std::string> written;
  write_figure_files(
      dir, "trajectories", W, H,
      [&](cairo_t* cr, double, double) {
        grid_header(cr, caption, columns, left, cell, top);
        for (std::size_t r = 0; r < rows.size() && r < paths.size(); ++r) {
          // One scale per row: every column's truth and prediction fit, at least 1 m across.
          std::vector<const std::vector<Eigen::Vector2d>*> all;
          for (const PathPair& p : paths[r]) all.insert(all.end(), {&p.truth, &p.predicted});
          const TopView row_view = fit_top_view(all, 0, 0, cell, 12);
          cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
          text(cr, rows[r], 8, top + r * cell + cell / 2 - 8, 13);
          char scale[48];
          std::snprintf(scale, sizeof scale, "%.1f m across", row_view.span_m());
          cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
          text(cr, scale, 8, top + r * cell + cell / 2 + 10, 11);
          for (std::size_t c = 0; c < paths[r].size(); ++c) {
            const double x0 = left + c * cell, y0 = top + r * cell;
            TopView view = row_view;  // the row's scale, this cell's centre
            view.centre_px = Eigen::Vector2d(x0 + 0.5 * cell, y0 + 0.5 * cell);
            cairo_rectangle(cr, x0 + 4, y0 + 4, cell - 8, cell - 8);
            cairo_set_source_rgb(cr, 0.97, 0.97, 0.975);
            cairo_fill_preserve(cr);
            cairo_set_source_rgb(cr, 0.8, 0.8, 0.82);
            cairo_set_line_width(cr, 0.8);
            cairo_stroke(cr);
            const PathPair& p = paths[r][c];
            draw_path_pair(cr, view, p.truth, p.predicted, static_cast<int>(p.truth.size()) - 1, map, max_m,
                           {2.2, 3.6, 2.2}, {0.62, 0.62, 0.65});
            if (!p.truth.empty()) {
              const Eigen::Vector2d q = view.at(p.truth.front());
              cairo_set_source_rgb(cr, 0.2, 0.2, 0.22);
              cairo_arc(cr, q.x(), q.y(), 3, 0, 2 * M_PI);
              cairo_fill(cr);
            }
          }
        }
        figure_colour_bar(cr, map, max_m, left + columns.size() * cell + 20, top,
                          std::max(40.0, rows.size() * cell - 20), "distance");
      },
      written);
  return written;
}

}  // namespace imuposer
