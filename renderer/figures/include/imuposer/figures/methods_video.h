// A comparison of several methods on one (sequence, combination): the ground truth beside each method's
// prediction, each coloured by its own root-aligned per-vertex error and labelled with its name and its
// per-frame MPJVE, and optionally a difference panel (methods A, B: B's per-vertex error minus A's on the
// diverging blue_red map, blue where B is better, shown on the truth's mesh, with its own colour bar).
// Panels are drawn one by one with one camera for all of them and the whole sequence (framed on the union
// of every panel's body over up to 32 sampled frames), so sizes compare across panels and frames. Layout:
// one row while each panel is at least 0.45 × the frame height wide, else two rows (1280×720 with 3 methods:
// 2 × 2 panels of 640 × 360). `render --pred` and `report` with one method and no difference panel use
// comparison_video.h (both bodies in one scene).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "imuposer/figures/comparison_video.h"

namespace imuposer {

inline constexpr int kMaxMethodsPerVideo = 4;

struct MethodPrediction {
  std::string name;  // the panel's label
  Motion motion;     // the truth's frame count and rate
};

struct MethodsVideoOptions {
  ComparisonOptions video;  // size, view, error map, combination, title, encoder (second_row: not used)
  // (A, B) indices into the methods: a panel of B's error minus A's. nullopt: none.
  std::optional<std::pair<int, int>> difference;
  double difference_max_m = 0.2;  // the diverging map spans ±this
};

// Where panel `i` of `panels` lies in a width × height frame (pixels; see the header's layout rule).
struct PanelRect {
  int x = 0, y = 0, w = 0, h = 0;
};
std::vector<PanelRect> method_panel_layout(int panels, int width, int height);

// Draws the frames of one comparison (a GL context, the shared camera, the compositor).
class MethodsFrames {
 public:
  // InputError for no method or more than kMaxMethodsPerVideo, a prediction of another length or rate than
  // the truth (naming the method), a difference naming a method that is not there (or the same one twice),
  // a bad size.
  MethodsFrames(const BodyModel& body, const Motion& truth, std::vector<MethodPrediction> methods,
                const MethodsVideoOptions& options);
  ~MethodsFrames();
  MethodsFrames(const MethodsFrames&) = delete;
  MethodsFrames& operator=(const MethodsFrames&) = delete;

  int frames() const;
  const std::vector<PoseErrors>& errors() const;  // per method, in order (metrics.h)
  // Frame `f` (0 … frames − 1) composed: RGBA, overlay drawn.
  void draw(int f, Image& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Every frame of MethodsFrames, encoded to `out` (video_writer.h). Returns each method's metrics.
// `on_frame(f, image)` with each composed frame.
std::vector<PoseErrors> write_methods_video(const BodyModel& body, const Motion& truth,
                                            std::vector<MethodPrediction> methods, const MethodsVideoOptions& options,
                                            const std::string& out,
                                            const std::function<void(int, const Image&)>& on_frame = {});

}  // namespace imuposer
