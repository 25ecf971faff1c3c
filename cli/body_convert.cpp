// `imuposer body convert --makehuman DIR --out FILE`
// `imuposer body convert --rigged MESH --map MAP.json --out FILE`
// `imuposer body convert --smpl-pkl FILE.pkl --out FILE`
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/body/makehuman_import.h"
#include "imuposer/body/rigged_mesh_import.h"
#include "imuposer/core/error.h"

namespace imuposer::cli {

void add_body_convert(CLI::App& body) {
  auto* cmd = add_command(body, "body convert");
  struct Args {
    std::string makehuman, rigged, map, smpl_pkl, out;
  };
  auto a = std::make_shared<Args>();
  auto* mh = cmd->add_option("--makehuman", a->makehuman,
                             "MakeHuman data folder (base.obj, default.mhskel, default_weights.mhw, targets/)");
  auto* rg = cmd->add_option("--rigged", a->rigged, "Rigged mesh readable by assimp (.glb/.gltf/.fbx/.dae)");
  cmd->add_option("--map", a->map,
                  "JSON joint-name map for --rigged (SMPL joint → source bone; see docs/body-models.md)");
  auto* pk = cmd->add_option("--smpl-pkl", a->smpl_pkl,
                             "The official SMPL model pickle (basicModel_*_lbs_10_207_0_v1.0.0.pkl, SMPL_*.pkl)");
  cmd->add_option("--out", a->out, "Output body model .npz")->required();
  mh->excludes(rg);
  mh->excludes(pk);
  rg->excludes(pk);
  cmd->callback([a] {
    BodyModel b;
    if (!a->makehuman.empty()) {
      b = import_makehuman(a->makehuman);
    } else if (!a->rigged.empty()) {
      if (a->map.empty())
        throw CLI::ValidationError("--rigged", "needs --map MAP.json (SMPL joint name → source bone name)");
      b = import_rigged_mesh(a->rigged, a->map);
    } else if (!a->smpl_pkl.empty()) {
      b = body_model_from_pickle(a->smpl_pkl);
    } else {
      throw CLI::ValidationError("body convert", "give --makehuman DIR, --rigged MESH --map MAP.json or --smpl-pkl FILE.pkl");
    }
    if (b.height() < 0.5 || b.height() > 2.5)
      std::cerr << "imuposer: warning: the converted body is " << b.height()
                << " m tall; if that is wrong, set \"scale\" (metres per unit) in the joint map\n";
    save_body_model(b, a->out);
    std::cout << "wrote " << a->out << ": " << b.name << ", " << b.vertex_count() << " vertices, " << b.joint_count()
              << " joints, height " << b.height() << " m, " << b.shape_count() << " shapes\n";
  });
}

}  // namespace imuposer::cli
