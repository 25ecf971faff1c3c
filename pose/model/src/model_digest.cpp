#include "imuposer/model/model_digest.h"

#include "imuposer/core/digest.h"
#include "imuposer/core/error.h"

namespace imuposer {

std::string model_digest(const PoseModel& model) {
  Digest d;
  d.text(model.metadata_json());
  try {
    for (const auto& [name, a] : model.weights()) {
      d.text(name);
      const std::vector<double> v = a.to_doubles();
      d.bytes(v.data(), v.size() * sizeof(double));
    }
  } catch (const InputError&) {
    d.text("torchscript without official names");
  }
  return d.hex();
}

}  // namespace imuposer
