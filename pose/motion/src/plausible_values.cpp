#include "imuposer/motion/plausible_values.h"

#include <sstream>

#include "imuposer/core/error.h"
#include "imuposer/core/rotation.h"

namespace imuposer {

Eigen::Matrix3d checked_axis_angle(const Eigen::Vector3d& aa, const std::string& what, long frame, int joint) {
  const auto where = [&] { return what + ": frame " + std::to_string(frame) + ", joint " + std::to_string(joint); };
  if (!aa.allFinite()) throw InputError(where() + ": NaN or infinite axis-angle");
  if (!(aa.norm() <= kMaxAxisAngleRad)) {
    std::ostringstream o;
    o << where() << ": an axis-angle of " << aa.norm() << " rad (more than two turns: not a pose)";
    throw InputError(o.str());
  }
  return axis_angle_to_matrix(aa);
}

Eigen::VectorXd checked_betas(std::span<const double> betas, const std::string& what) {
  if (betas.size() > kMaxBetas)
    throw InputError(what + ": " + std::to_string(betas.size()) + " betas (at most " + std::to_string(kMaxBetas) +
                     ")");
  for (std::size_t i = 0; i < betas.size(); ++i)
    if (!(std::abs(betas[i]) <= kMaxAbsBeta)) {
      std::ostringstream o;
      o << what << ": beta " << i << " is " << betas[i] << " (expected finite, within ±" << kMaxAbsBeta << ")";
      throw InputError(o.str());
    }
  return Eigen::Map<const Eigen::VectorXd>(betas.data(), static_cast<Eigen::Index>(betas.size()));
}

void check_translation(const Eigen::Vector3d& t, const std::string& what, long frame) {
  if (!t.allFinite()) throw InputError(what + ": frame " + std::to_string(frame) + " holds NaN or infinite values");
  if (!(t.cwiseAbs().maxCoeff() <= kMaxTranslationM))
    throw InputError(what + ": frame " + std::to_string(frame) + ": a translation more than 10 km from the origin");
}

}  // namespace imuposer
