// `imuposer body generate --out FILE`: regenerates the procedural default body (deterministic).
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/body/procedural_body.h"

namespace imuposer::cli {

void add_body_generate(CLI::App& body) {
  auto* cmd = add_command(body, "body generate");
  auto out = std::make_shared<std::string>();
  cmd->add_option("--out", *out, "Output body model .npz")->required();
  cmd->callback([out] {
    const BodyModel b = generate_procedural_body();
    save_body_model(b, *out);
    std::cout << "wrote " << *out << ": " << b.vertex_count() << " vertices, " << b.faces.rows() << " faces, height "
              << b.height() << " m\n";
  });
}

}  // namespace imuposer::cli
