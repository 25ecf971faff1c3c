// `imuposer body export [--body FILE] [--pose POSE.json] [--colour uniform|joints] --out MESH.(ply|obj|glb)`
// `imuposer body export [--body FILE] --rigged --out BODY.(glb|dae)`
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/body/mesh_export.h"
#include "imuposer/body/pose_file.h"
#include "imuposer/body/skinning.h"
#include "imuposer/core/error.h"

namespace imuposer::cli {

void add_body_export(CLI::App& body) {
  auto* cmd = add_command(body, "body export");
  struct Args {
    std::string body, pose, out, colour = "uniform";
    bool rigged = false;
  };
  auto a = std::make_shared<Args>();
  add_body_option(*cmd, a->body);
  cmd->add_option("--pose", a->pose, "Pose JSON (see samples/poses/bent.json); default: rest pose");
  cmd->add_option("--colour", a->colour, "Vertex colours: uniform (mannequin grey) or joints (dominant skinning joint)")
      ->check(CLI::IsMember({"uniform", "joints"}))
      ->default_str("uniform");
  cmd->add_flag("--rigged", a->rigged,
                "Write the rest-pose body with its skeleton and skinning weights (.glb or .dae)");
  cmd->add_option("--out", a->out, "Output mesh: .ply, .obj or .glb (with --rigged: .glb or .dae)")->required();
  cmd->callback([a] {
    if (a->rigged) {
      if (!a->pose.empty())
        throw InputError("--rigged writes the rest pose with its skeleton; pose it in your tool instead of --pose");
      const BodyModel b = load_body_or_default(a->body);
      export_rigged_body(b, a->out);
      std::cout << "wrote " << a->out << " (rigged: " << b.joint_count() << " joints, " << b.vertex_count()
                << " vertices)\n";
      return;
    }
    const MeshFormat format = mesh_format_for_path(a->out);  // checks the extension before any work
    const BodyModel b = load_body_or_default(a->body);
    const Pose pose = a->pose.empty() ? identity_pose(b.joint_count()) : read_pose_file(a->pose, b);
    const Vertices v = Skinner(b).skin(pose);
    const auto colours = a->colour == "joints" ? joint_colours(b) : uniform_colours(b.vertex_count());
    export_mesh(v, b.faces, colours, a->out, format);
    std::cout << "wrote " << a->out << " (" << v.rows() << " vertices, " << b.faces.rows() << " faces)\n";
  });
}

}  // namespace imuposer::cli
