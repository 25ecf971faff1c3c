#include "imuposer/scoring/root_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "imuposer/body/skinning.h"
#include "imuposer/core/error.h"
#include "imuposer/scoring/root_motion.h"

namespace imuposer {

namespace {
// Mean over windows of `w` frames (not across a cut) of |Δa − Δb| (metres), and their count; a clip shorter than
// a window is one window, its whole length (between cuts: the longest part).
std::pair<double, long> displacement_error(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                           const std::vector<bool>& cut, int w) {
  const long n = static_cast<long>(a.size());
  double sum = 0;
  long count = 0;
  long first = 0, best_first = 0, best_len = 0;
  while (first < n) {  // parts between cuts
    long end = first + 1;
    while (end < n && !cut[static_cast<std::size_t>(end)]) ++end;
    if (end - first > best_len) {
      best_len = end - first;
      best_first = first;
    }
    for (long s = first; s + w < end; ++s) {
      const auto i = static_cast<std::size_t>(s), j = static_cast<std::size_t>(s + w);
      sum += ((a[j] - a[i]) - (b[j] - b[i])).norm();
      ++count;
    }
    first = end;
  }
  if (count == 0 && best_len > 1) {
    const auto i = static_cast<std::size_t>(best_first), j = static_cast<std::size_t>(best_first + best_len - 1);
    return {((a[j] - a[i]) - (b[j] - b[i])).norm(), 1};
  }
  return {count > 0 ? sum / static_cast<double>(count) : 0.0, count};
}

// Foot skating of one motion's ball tracks: the mean horizontal speed (m/s, central difference) of each ball over
// the frames it is down (within kSkateHeight of the tracks' own floor), and that frame count.
std::pair<double, long> skating(const FootTracks& t, const std::vector<bool>& cut, double fps) {
  const std::size_t n = t.ball[0].size();
  const double floor = floor_height(t);
  double sum = 0;
  long count = 0;
  for (std::size_t f = 0; f < n; ++f)
    for (int k = 0; k < 2; ++k) {
      const std::vector<Eigen::Vector3d>& b = t.ball[k];
      if (b[f].y() - floor >= kSkateHeight) continue;
      const std::size_t a = f == 0 ? 0 : f - 1, z = f + 1 < n ? f + 1 : f;
      if (z == a || cut[f] || (z > f && cut[z])) continue;
      sum += std::hypot(b[z].x() - b[a].x(), b[z].z() - b[a].z()) * fps / static_cast<double>(z - a);
      ++count;
    }
  return {count > 0 ? sum / static_cast<double>(count) : 0.0, count};
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}
}  // namespace

double path_length(const std::vector<Eigen::Vector3d>& root, const std::vector<bool>& cut, int step) {
  if (step < 1 || cut.size() != root.size())
    throw std::invalid_argument("path_length: step " + std::to_string(step) + ", " + std::to_string(root.size()) +
                                " positions, " + std::to_string(cut.size()) + " cut flags");
  double length = 0;
  const std::size_t n = root.size();
  std::size_t first = 0;  // each part between cuts: samples first, first + step, …, and its last frame
  while (first < n) {
    std::size_t end = first + 1;
    while (end < n && !cut[end]) ++end;
    for (std::size_t f = first; f + 1 < end;) {
      const std::size_t g = std::min(f + static_cast<std::size_t>(step), end - 1);
      length += std::hypot(root[g].x() - root[f].x(), root[g].z() - root[f].z());
      f = g;
    }
    first = end;
  }
  return length;
}

RootTruth root_truth(const BodyModel& body, const Motion& truth) {
  if (!(truth.fps >= 1)) throw InputError("root metrics: the truth is at " + std::to_string(truth.fps) + " fps");
  RootTruth t;
  t.fps = truth.fps;
  t.position = root_positions(truth);
  t.cut = root_cuts(truth.frames, truth.fps);
  t.path_m = path_length(t.position, t.cut, static_cast<int>(std::lround(truth.fps)));
  if (!t.travels()) return t;  // not scored: nothing more to compute
  t.skating_cm_s = skating(foot_tracks(body, truth.frames), t.cut, truth.fps).first * 100.0;
  const Skinner skinner(body);
  Vertices verts;
  GlobalPose g;
  const double floor = foot_floor(body, truth.frames);  // as the prediction's: its lowest foot vertex
  double sum = 0;
  for (const Pose& p : truth.frames) {
    skinner.skin(p, verts, g);
    sum += (verts.col(1).minCoeff() - floor) * 100.0;
  }
  t.lowest_vertex_cm = sum / truth.frame_count();
  return t;
}

RootErrors root_errors(const BodyModel& body, const Motion& predicted, const Motion& truth) {
  return root_errors(body, predicted, root_truth(body, truth));
}

RootErrors root_errors(const BodyModel& body, const Motion& predicted, const RootTruth& truth) {
  const int n = static_cast<int>(truth.position.size());
  if (predicted.frame_count() != n)
    throw InputError("root metrics: the prediction has " + std::to_string(predicted.frame_count()) +
                     " frames, the truth " + std::to_string(n));
  if (std::abs(predicted.fps - truth.fps) > 1e-6)
    throw InputError("root metrics: the prediction is at " + std::to_string(predicted.fps) + " fps, the truth at " +
                     std::to_string(truth.fps));
  RootErrors r;
  if (!truth.travels()) return r;
  const double fps = truth.fps;
  const std::vector<Eigen::Vector3d>& tt = truth.position;
  const std::vector<Eigen::Vector3d> pt = root_positions(predicted);
  r.clips = 1;
  r.path_m = truth.path_m;
  r.frames = n;
  const std::vector<Eigen::Vector3d> still(tt.size(), tt[0]);
  const int second = static_cast<int>(std::lround(fps));
  std::tie(r.displacement_1s_cm, r.windows_1s) = displacement_error(pt, tt, truth.cut, second);
  std::tie(r.displacement_5s_cm, r.windows_5s) = displacement_error(pt, tt, truth.cut, 5 * second);
  r.zero_displacement_1s_cm = displacement_error(still, tt, truth.cut, second).first;
  r.zero_displacement_5s_cm = displacement_error(still, tt, truth.cut, 5 * second).first;
  for (double* v :
       {&r.displacement_1s_cm, &r.displacement_5s_cm, &r.zero_displacement_1s_cm, &r.zero_displacement_5s_cm})
    *v *= 100.0;
  const double pred_path = path_length(pt, std::vector<bool>(pt.size(), false), second);
  r.distance_error_pct = std::abs(pred_path - truth.path_m) / truth.path_m * 100.0;
  r.distance_error_pct_median = r.distance_error_pct;
  r.clip_distance_error_pct = {r.distance_error_pct};
  // The balls standing still (the predicted poses at the truth's first position), and where the prediction's
  // translation takes them: the same forward kinematics, shifted.
  Motion zero = predicted;
  for (Pose& p : zero.frames) p.translation = still[0];
  const FootTracks zero_feet = foot_tracks(body, zero.frames);
  FootTracks feet = zero_feet;
  for (int k = 0; k < 2; ++k)
    for (int f = 0; f < n; ++f) feet.ball[k][static_cast<std::size_t>(f)] += pt[static_cast<std::size_t>(f)] - still[0];
  double v;
  std::tie(v, r.contact_frames) = skating(feet, truth.cut, fps);
  r.foot_skating_cm_s = v * 100.0;
  r.zero_foot_skating_cm_s = skating(zero_feet, truth.cut, fps).first * 100.0;
  r.truth_foot_skating_cm_s = truth.skating_cm_s;
  const Skinner skinner(body);
  Vertices verts;
  GlobalPose g;
  double lowest_sum = 0;
  r.lowest_vertex_min_cm = HUGE_VAL;
  for (const Pose& p : predicted.frames) {
    skinner.skin(p, verts, g);
    const double low = verts.col(1).minCoeff() * 100.0;
    lowest_sum += low;
    r.lowest_vertex_min_cm = std::min(r.lowest_vertex_min_cm, low);
  }
  r.lowest_vertex_cm = lowest_sum / n;
  r.truth_lowest_vertex_cm = truth.lowest_vertex_cm;
  return r;
}

RootErrors mean_root_errors(const std::vector<RootErrors>& parts) {
  RootErrors m;
  m.lowest_vertex_min_cm = HUGE_VAL;
  for (const RootErrors& p : parts) {
    if (p.clips == 0) continue;
    m.clips += p.clips;
    m.windows_1s += p.windows_1s;
    m.windows_5s += p.windows_5s;
    m.contact_frames += p.contact_frames;
    m.frames += p.frames;
    m.clip_distance_error_pct.insert(m.clip_distance_error_pct.end(), p.clip_distance_error_pct.begin(),
                                     p.clip_distance_error_pct.end());
    m.lowest_vertex_min_cm = std::min(m.lowest_vertex_min_cm, p.lowest_vertex_min_cm);
  }
  if (m.clips == 0) return RootErrors{};
  for (const RootErrors& p : parts) {
    if (p.clips == 0) continue;
    const double c = static_cast<double>(p.clips) / m.clips;
    const double f = static_cast<double>(p.frames) / static_cast<double>(m.frames);
    const double a = m.windows_1s > 0 ? static_cast<double>(p.windows_1s) / static_cast<double>(m.windows_1s) : 0;
    const double b = m.windows_5s > 0 ? static_cast<double>(p.windows_5s) / static_cast<double>(m.windows_5s) : 0;
    const double k =
        m.contact_frames > 0 ? static_cast<double>(p.contact_frames) / static_cast<double>(m.contact_frames) : 0;
    m.path_m += c * p.path_m;
    m.displacement_1s_cm += a * p.displacement_1s_cm;
    m.zero_displacement_1s_cm += a * p.zero_displacement_1s_cm;
    m.displacement_5s_cm += b * p.displacement_5s_cm;
    m.zero_displacement_5s_cm += b * p.zero_displacement_5s_cm;
    m.distance_error_pct += c * p.distance_error_pct;
    m.foot_skating_cm_s += k * p.foot_skating_cm_s;
    // Standing still's and the truth's own skating by frames: the prediction's contact frames are not theirs
    // (weighted by them, the truth's own read differently per combination).
    m.zero_foot_skating_cm_s += f * p.zero_foot_skating_cm_s;
    m.truth_foot_skating_cm_s += f * p.truth_foot_skating_cm_s;
    m.lowest_vertex_cm += f * p.lowest_vertex_cm;
    m.truth_lowest_vertex_cm += f * p.truth_lowest_vertex_cm;
  }
  m.distance_error_pct_median = median(m.clip_distance_error_pct);
  return m;
}

}  // namespace imuposer
