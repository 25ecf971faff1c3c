// `imuposer body proportions [--body FILE] [--stature F] [--arm F] [--leg F] [--girth F] --out FILE`: a body
// of another build (body_family.h's proportioned_body), e.g. to score a model on people taller or heavier
// than the one it was trained on (`eval --body`).
#include <iostream>
#include <tuple>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/body/body_family.h"
#include "imuposer/body/body_model_io.h"

namespace imuposer::cli {

void add_body_proportions(CLI::App& body) {
  auto* cmd = add_command(body, "body proportions");
  auto out = std::make_shared<std::string>();
  auto body_path = std::make_shared<std::string>();
  auto p = std::make_shared<BodyProportions>();
  add_body_option(*cmd, *body_path);
  const std::tuple<const char*, double*, const char*> factors[] = {
      {"--stature", &p->stature, "Every segment's length and cross-section × this (synth draws 0.90–1.10)"},
      {"--arm", &p->arm, "Arm segments' length beyond stature × this (synth draws 0.96–1.04)"},
      {"--leg", &p->leg, "Leg segments' length beyond stature × this (synth draws 0.96–1.04)"},
      {"--girth", &p->girth, "Every segment's cross-section beyond stature × this (synth draws 0.88–1.21)"}};
  for (const auto& [flag, field, help] : factors)
    cmd->add_option(flag, *field, help)->default_val(1.0)->check(finite_range(0.5, 2.0));
  cmd->add_option("--out", *out, "Output body model .npz")->required();
  cmd->callback([out, body_path, p] {
    check_output_file(*out, "--out");
    const BodyModel source = load_body_or_default(*body_path);
    BodyModel b = proportioned_body(source, *p);
    validate_body_model(b, *out);
    save_body_model(b, *out);
    std::cout << "wrote " << *out << ": " << b.vertex_count() << " vertices, height " << b.height() << " m (from "
              << source.height() << " m)\n";
  });
}

}  // namespace imuposer::cli
