#include "imuposer/model/model_digest.h"

#include "imuposer/core/digest.h"
#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"

namespace imuposer {

std::string model_digest(const PoseModel& model, const std::string& source) {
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
    if (!source.empty()) {
      const std::vector<std::uint8_t> bytes = read_binary_file(source, "TorchScript module");
      d.bytes(bytes.data(), bytes.size());
    }
  }
  return d.hex();
}

}  // namespace imuposer
