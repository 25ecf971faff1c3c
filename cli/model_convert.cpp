// `imuposer model convert [--model IN] [--meta EXTRA.json] --out OUT`: a model file (.npz) or TorchScript module (.pt,
// .pth, .ts, .torchscript) to either form, by OUT's extension. TorchScript → .npz keeps the weights
// under the official names with imuposer's metadata (so the Eigen path and refinement use them);
// .npz → TorchScript gives a module torch.jit.load reads in Python. `--meta EXTRA.json` (to .npz): its
// top-level keys replace the model's (e.g. training_data and licence for weights trained without them).
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/json_file.h"
#include "imuposer/model/pose_model.h"

namespace imuposer::cli {

void add_model_convert(CLI::App& model) {
  auto* cmd = add_command(model, "model convert");
  auto in = std::make_shared<std::string>(), out = std::make_shared<std::string>();
  add_model_option(*cmd, *in, /*torchscript=*/true);
  cmd->add_option("--out", *out, "File to write: .npz (model file) or .pt/.pth/.ts/.torchscript (TorchScript)")
      ->required();
  auto extra = std::make_shared<std::string>();
  cmd->add_option("--meta", *extra,
                  "JSON object whose top-level keys replace the model's metadata (training_data, licence, ...; .npz only)");
  cmd->callback([in, out, extra] {
    check_output_file(*out, "--out", /*streams_ok=*/false);
    if (!extra->empty() && is_torchscript_path(*out))
      throw CLI::ValidationError("--meta", "goes with an .npz --out (a TorchScript module keeps no metadata)");
    const PoseModel m = PoseModel::load_or_default(*in);
    if (lower_extension(*out) == ".npz") {
      nlohmann::ordered_json meta = nlohmann::ordered_json::parse(m.metadata_json());
      if (m.is_torchscript()) meta["converted_from"] = in->empty() ? "the shipped model" : *in;
      if (!extra->empty()) {
        const nlohmann::json add = read_json_file(*extra, "metadata (--meta)");
        if (!add.is_object()) throw InputError(*extra + ": expected a JSON object");
        for (const auto& [k, v] : add.items()) meta[k] = v;
      }
      m.save(*out, meta.dump());
    } else if (is_torchscript_path(*out)) {
      m.save_torchscript(*out);
      if (m.has_translation())  // the official module's forward has no place for it
        std::cerr << "model convert: " << *out
                  << " holds the pose network only (its root-motion network stays in the .npz)\n";
    } else {
      throw InputError("--out " + *out + ": expected .npz or .pt/.pth/.ts/.torchscript");
    }
    std::cout << "wrote " << *out << " (H = " << m.architecture().hidden << ", " << m.parameter_count()
              << " parameters)\n";
  });
}

}  // namespace imuposer::cli
