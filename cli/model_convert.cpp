// `imuposer model convert [--model IN] --out OUT`: a model file (.npz) or TorchScript module (.pt,
// .pth, .ts, .torchscript) to either form, by OUT's extension. TorchScript → .npz keeps the weights
// under the official names with imuposer's metadata (so the Eigen path and refinement use them);
// .npz → TorchScript gives a module torch.jit.load reads in Python.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/model/pose_model.h"

namespace imuposer::cli {

void add_model_convert(CLI::App& model) {
  auto* cmd = add_command(model, "model convert");
  auto in = std::make_shared<std::string>(), out = std::make_shared<std::string>();
  add_model_option(*cmd, *in, /*torchscript=*/true);
  cmd->add_option("--out", *out, "File to write: .npz (model file) or .pt/.pth/.ts/.torchscript (TorchScript)")
      ->required();
  cmd->callback([in, out] {
    check_output_file(*out, "--out", /*streams_ok=*/false);
    const PoseModel m = PoseModel::load_or_default(*in);
    if (lower_extension(*out) == ".npz") {
      nlohmann::ordered_json meta = nlohmann::ordered_json::parse(m.metadata_json());
      if (m.is_torchscript()) meta["converted_from"] = in->empty() ? "the shipped model" : *in;
      m.save(*out, meta.dump());
    } else if (is_torchscript_path(*out)) {
      m.save_torchscript(*out);
    } else {
      throw InputError("--out " + *out + ": expected .npz or .pt/.pth/.ts/.torchscript");
    }
    std::cout << "wrote " << *out << " (H = " << m.architecture().hidden << ", " << m.parameter_count()
              << " parameters)\n";
  });
}

}  // namespace imuposer::cli
