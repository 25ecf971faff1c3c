#include "imuposer/figures/methods_video.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "encode_queue.h"
#include "imuposer/body/skinning.h"
#include "imuposer/core/error.h"
#include "imuposer/figures/compositor.h"
#include "imuposer/gl/vertex_error.h"

namespace imuposer {

std::vector<PanelRect> method_panel_layout(int panels, int width, int height) {
  const bool one_row = width / std::max(panels, 1) >= 0.45 * height;
  const int rows = one_row || panels < 2 ? 1 : 2, cols = (panels + rows - 1) / rows;
  const int w = width / cols, h = height / rows;
  std::vector<PanelRect> out;
  for (int i = 0; i < panels; ++i) out.push_back({(i % cols) * w, (i / cols) * h, w, h});
  return out;
}

struct MethodsFrames::Impl {
  const BodyModel& body;
  const Motion& truth;
  std::vector<MethodPrediction> methods;
  MethodsVideoOptions o;
  Skinner skinner;
  std::vector<PoseErrors> errors;
  std::vector<PanelRect> layout;  // truth, the methods, the difference
  Camera camera;
  std::unique_ptr<Renderer> renderer;
  Compositor compositor;
  Image panel;

  Impl(const BodyModel& b, const Motion& t, std::vector<MethodPrediction> m, const MethodsVideoOptions& options)
      : body(b), truth(t), methods(std::move(m)), o(options), skinner(b), compositor(options.video.width, options.video.height) {}

  int panels() const { return 1 + static_cast<int>(methods.size()) + (o.difference ? 1 : 0); }

  // Frame f's meshes: the truth, then each method's (on the truth's root translation), all moved so the
  // truth's root is over x = z = 0; and each method's per-vertex error.
  struct Meshes {
    std::vector<Vertices> vertices;
    std::vector<Eigen::VectorXd> errors;
  };
  Meshes meshes(int f) const {
    Meshes m;
    Vertices tv;
    GlobalPose tg;
    skinner.skin(truth.frames[f], tv, tg);
    const Eigen::Vector3d root = tg.joints.row(0).transpose();
    const Eigen::RowVector3d centre(root.x(), 0, root.z());
    for (const MethodPrediction& method : methods) {
      Pose shown = method.motion.frames[f];
      shown.translation = truth.frames[f].translation;
      Vertices pv;
      GlobalPose pg;
      skinner.skin(shown, pv, pg);
      m.errors.push_back(vertex_error(pv, pg.joints.row(0).transpose(), tv, root));
      pv.rowwise() -= centre;
      m.vertices.push_back(std::move(pv));
    }
    tv.rowwise() -= centre;
    m.vertices.insert(m.vertices.begin(), std::move(tv));
    return m;
  }

  void fit_camera() {
    const PanelRect& p = layout.front();
    const int n = truth.frame_count(), samples = std::min(n, 32);
    Bounds all{Eigen::Vector3d::Constant(HUGE_VAL), Eigen::Vector3d::Constant(-HUGE_VAL)};
    for (int k = 0; k < samples; ++k) {
      const int f = samples == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(k) * (n - 1) / (samples - 1)));
      for (const Vertices& v : meshes(f).vertices) {
        all.lo = all.lo.cwiseMin(v.colwise().minCoeff().transpose());
        all.hi = all.hi.cwiseMax(v.colwise().maxCoeff().transpose());
      }
    }
    // Room above the bodies for the panels' two lines of text (~70 px at 720p, compositor.h's scale).
    const double text = std::min(0.3, 72 * overlay_unit(o.video.height) / p.h);
    all.hi.y() += (all.hi.y() - all.lo.y()) * text / (1 - text);
    camera = frame_view(o.video.view, all, static_cast<double>(p.w) / p.h);
  }

  void draw(int f, Image& out) {
    const ComparisonOptions& v = o.video;
    Meshes m = meshes(f);
    out = Image(v.width, v.height, 4);
    std::fill(out.pixels.begin(), out.pixels.end(), 255);  // the scenes' background: white
    const auto put = [&](int index, Vertices vertices, Eigen::MatrixX3f colours) {
      Scene scene;
      SceneBody b;
      b.vertices = std::move(vertices);
      b.faces = &body.faces;
      b.colours = std::move(colours);
      scene.bodies.push_back(std::move(b));
      scene.camera = camera;
      renderer->render(scene, panel);
      const PanelRect& r = layout[static_cast<std::size_t>(index)];
      for (int y = 0; y < r.h; ++y)
        std::copy_n(panel.at(0, y), static_cast<std::size_t>(r.w) * 4, out.at(r.x, r.y + y));
    };
    put(0, m.vertices[0], {});
    for (std::size_t i = 0; i < methods.size(); ++i)
      put(static_cast<int>(i) + 1, m.vertices[i + 1], error_colours(m.errors[i], v.colour_map, 0, v.error_max_m));
    FrameOverlay overlay;
    overlay.combination = v.combination;
    overlay.devices = overlay_devices(v.combination);
    overlay.title = v.title;
    overlay.frame = f;
    overlay.frames = truth.frame_count();
    overlay.time_s = f / truth.fps;
    overlay.compact_devices = true;
    const LocationSet shown = overlay.devices;
    overlay.panels.push_back(
        {0.0 + layout[0].x, 0.0 + layout[0].y, 0.0 + layout[0].w, "Ground truth",
         v.combination.empty() ? ""
                               : v.combination + (shown.size() > 0 ? ", " + std::to_string(shown.size()) +
                                                                         (shown.size() == 1 ? " device" : " devices")
                                                                   : std::string())});
    char line[160];
    for (std::size_t i = 0; i < methods.size(); ++i) {
      const PanelRect& r = layout[i + 1];
      std::snprintf(line, sizeof line, "MPJVE %.1f cm", errors[i].frame_mpjve_cm[f]);
      overlay.panels.push_back({0.0 + r.x, 0.0 + r.y, 0.0 + r.w, methods[i].name, line});
    }
    const PanelRect& last = layout[methods.size()];
    overlay.bars.push_back({v.colour_map, 0, v.error_max_m, 0.0 + last.x + last.w, last.y + 0.28 * last.h,
                            0.45 * last.h, "error (m)"});
    if (o.difference) {
      const auto [a, b] = *o.difference;
      const Eigen::VectorXd d = m.errors[static_cast<std::size_t>(b)] - m.errors[static_cast<std::size_t>(a)];
      put(panels() - 1, m.vertices[0], error_colours(d, ColourMap::blue_red, -o.difference_max_m, o.difference_max_m));
      const PanelRect& r = layout.back();
      const std::string& na = methods[static_cast<std::size_t>(a)].name, &nb = methods[static_cast<std::size_t>(b)].name;
      std::snprintf(line, sizeof line, "MPJVE %+.1f cm, blue: %s better",
                    errors[static_cast<std::size_t>(b)].frame_mpjve_cm[f] - errors[static_cast<std::size_t>(a)].frame_mpjve_cm[f],
                    nb.c_str());
      overlay.panels.push_back({0.0 + r.x, 0.0 + r.y, 0.0 + r.w, nb + " vs " + na, line});
      overlay.bars.push_back({ColourMap::blue_red, -o.difference_max_m, o.difference_max_m, 0.0 + r.x + r.w,
                              r.y + 0.28 * r.h, 0.45 * r.h, "Δ error (m)"});
    }
    compositor.draw(out, overlay);
  }
};

MethodsFrames::MethodsFrames(const BodyModel& body, const Motion& truth, std::vector<MethodPrediction> methods,
                             const MethodsVideoOptions& o) {
  if (methods.empty()) throw InputError("no method to show");
  if (methods.size() > static_cast<std::size_t>(kMaxMethodsPerVideo))
    throw InputError(std::to_string(methods.size()) + " methods: a video shows at most " +
                     std::to_string(kMaxMethodsPerVideo));
  if (truth.frame_count() == 0) throw InputError("no frames to render");
  for (const MethodPrediction& m : methods) {
    if (m.motion.frame_count() != truth.frame_count())
      throw InputError("method '" + m.name + "': " + std::to_string(m.motion.frame_count()) +
                       " frames, the truth " + std::to_string(truth.frame_count()) + " (same length and rate needed)");
    if (std::abs(m.motion.fps - truth.fps) > 1e-6)
      throw InputError("method '" + m.name + "': at " + std::to_string(m.motion.fps) + " fps, the truth at " +
                       std::to_string(truth.fps));
  }
  if (o.difference) {
    const auto [a, b] = *o.difference;
    const int n = static_cast<int>(methods.size());
    if (a < 0 || b < 0 || a >= n || b >= n || a == b)
      throw InputError("the difference panel needs two different methods of the " + std::to_string(n) + " shown");
  }
  if (!(o.difference_max_m > 0)) throw InputError("the difference panel's range must be above 0 m");
  check_image_size(o.video.width, o.video.height);
  impl_ = std::make_unique<Impl>(body, truth, std::move(methods), o);
  Impl& m = *impl_;
  for (const MethodPrediction& p : m.methods) m.errors.push_back(pose_errors(body, p.motion, truth));
  m.layout = method_panel_layout(m.panels(), o.video.width, o.video.height);
  check_image_size(m.layout.front().w, m.layout.front().h);
  m.renderer = std::make_unique<Renderer>(o.video.gl, RenderSettings{m.layout.front().w, m.layout.front().h,
                                                                      o.video.anti_aliasing});
  m.fit_camera();
}

MethodsFrames::~MethodsFrames() = default;

int MethodsFrames::frames() const { return impl_->truth.frame_count(); }

const std::vector<PoseErrors>& MethodsFrames::errors() const { return impl_->errors; }

void MethodsFrames::draw(int f, Image& out) {
  if (f < 0 || f >= frames()) throw std::out_of_range("MethodsFrames::draw: no such frame");
  impl_->draw(f, out);
}

std::vector<PoseErrors> write_methods_video(const BodyModel& body, const Motion& truth,
                                            std::vector<MethodPrediction> methods, const MethodsVideoOptions& o,
                                            const std::string& out,
                                            const std::function<void(int, const Image&)>& on_frame) {
  MethodsFrames frames(body, truth, std::move(methods), o);
  VideoOptions vo = o.video.video;
  vo.fps = truth.fps;
  VideoWriter writer(out, o.video.width, o.video.height, vo);
  EncodeQueue queue(writer, 2);
  Image frame;
  for (int f = 0; f < frames.frames(); ++f) {
    frames.draw(f, frame);
    if (on_frame) on_frame(f, frame);
    queue.push(frame);
  }
  queue.close();
  writer.finish();
  return frames.errors();
}

}  // namespace imuposer
