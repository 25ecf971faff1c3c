#include "imuposer/motion/prediction_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/npy.h"
#include "imuposer/core/pickle.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"
#include "imuposer/motion/plausible_values.h"

namespace imuposer {

Motion motion_from_pose_array(const NpyArray& a, double fps, const std::string& what) {
  const auto& s = a.shape;
  const bool axis_angle = (s.size() == 2 && s[1] == 72) || (s.size() == 3 && s[1] == 24 && s[2] == 3);
  const bool matrices = (s.size() == 2 && s[1] == 216) || (s.size() == 4 && s[1] == 24 && s[2] == 3 && s[3] == 3);
  if (!axis_angle && !matrices)
    throw InputError(what + ": poses of shape (N, 72), (N, 24, 3), (N, 24, 3, 3) or (N, 216) expected");
  const std::vector<double> v = a.to_doubles();
  for (const double x : v)
    if (!std::isfinite(x)) throw InputError(what + ": holds NaN or infinite values");
  const std::int64_t n = s[0];
  if (n < 1) throw InputError(what + ": no frames");
  Motion m;
  m.fps = fps;
  m.frames.resize(static_cast<std::size_t>(n));
  for (std::int64_t f = 0; f < n; ++f) {
    Pose& p = m.frames[static_cast<std::size_t>(f)];
    p.rotations.resize(24);
    for (int j = 0; j < 24; ++j) {
      if (axis_angle) {
        const double* x = &v[static_cast<std::size_t>((f * 24 + j) * 3)];
        p.rotations[j] = checked_axis_angle(Eigen::Vector3d(x[0], x[1], x[2]), what, static_cast<long>(f), j);
      } else {
        const double* x = &v[static_cast<std::size_t>((f * 24 + j) * 9)];
        Eigen::Matrix3d R;
        R << x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8];
        if (!is_rotation(R, 1e-3))
          throw InputError(what + ": frame " + std::to_string(f) + ", joint " + std::to_string(j) +
                           ": not a rotation matrix");
        p.rotations[j] = R;
      }
    }
  }
  return m;
}

Motion read_prediction(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".npy")
    return motion_from_pose_array(parse_npy(read_binary_file(path, "prediction"), path), kOfficialPredictionFps, path);
  if (ext == ".pt") {  // torch.save(tensor) of the official model's output
    const Pickle p = read_pickle_file(path);
    return motion_from_pose_array(p.to_array(p.root(), "tensor"), kOfficialPredictionFps, path);
  }
  return read_amass_motion(path);
}

}  // namespace imuposer
