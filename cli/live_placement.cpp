// `imuposer live placement --motions DIR [--eval DIR] [--out FILE.json] [--data TEXT] [--seed N] [--body FILE]`
// Trains the IMU-only pocket-or-hand model for phones without status (live/placement_classifier.h) on
// the virtual IMUs of the motions below --motions, scores it on those below --eval (without --motions:
// scores the shipped model), and writes it to --out (assets/models/placement.json is the shipped one; the
// build embeds it). --data records what it was trained on and that data's licence.
#include <iomanip>
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/live/placement_classifier.h"
#include "imuposer/motion/motion.h"

namespace imuposer::cli {

void add_live_placement(CLI::App& live) {
  auto* cmd = add_command(live, "live placement");
  struct Args {
    std::string motions, eval, out, data, body;
    unsigned long long seed = 0;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--motions", a->motions, "Train on the motions below this folder (AMASS-schema .npz)");
  cmd->add_option("--eval", a->eval, "Score on the motions below this folder (never trained on)");
  cmd->add_option("--out", a->out, "Write the trained model here (JSON)");
  cmd->add_option("--data", a->data, "What the model is trained on and its licence, kept in the file");
  add_seed_option(*cmd, a->seed, "Seed of the phones' mounts");
  add_body_option(*cmd, a->body);
  cmd->callback([a] {
    if (a->motions.empty() && a->eval.empty())
      throw CLI::ValidationError("--motions", "give --motions (train) and/or --eval (score)");
    if (!a->out.empty() && a->motions.empty())
      throw CLI::ValidationError("--out", "needs --motions (something to train)");
    if (!a->out.empty()) check_output_file(a->out, "--out");
    const std::vector<std::string> train = a->motions.empty() ? std::vector<std::string>{} : list_motions(a->motions);
    const std::vector<std::string> test = a->eval.empty() ? std::vector<std::string>{} : list_motions(a->eval);
    const BodyModel body = load_body_or_default(a->body);
    PlacementModel model;
    if (!train.empty()) {
      std::vector<PlacementFeatures> x;
      std::vector<int> y;
      const int used = placement_windows(body, train, a->seed, x, y);
      if (used == 0) throw InputError(a->motions + ": no motion of at least 2 s");
      model = fit_placement_model(x, y, a->seed);
      model.data = a->data;
      long right = 0;
      for (std::size_t i = 0; i < x.size(); ++i) right += (model.p_hand(x[i]) >= 0.5) == (y[i] != 0);
      std::cout << "placement: trained on " << x.size() << " windows of " << used << " motions; training accuracy "
                << std::fixed << std::setprecision(1) << 100.0 * right / x.size() << " %\n";
    } else {
      model = shipped_placement_model();
    }
    if (!test.empty()) {
      std::vector<PlacementFeatures> x;
      std::vector<int> y;
      if (placement_windows(body, test, a->seed + 1, x, y) == 0)
        throw InputError(a->eval + ": no motion of at least 2 s");
      long right[2] = {0, 0}, n[2] = {0, 0};
      for (std::size_t i = 0; i < x.size(); ++i) {
        ++n[y[i]];
        right[y[i]] += (model.p_hand(x[i]) >= 0.5) == (y[i] != 0);
      }
      std::cout << "placement: on " << a->eval << ", " << x.size() << " windows: " << std::fixed << std::setprecision(1)
                << 100.0 * (right[0] + right[1]) / x.size() << " % right (pocket " << 100.0 * right[0] / n[0]
                << " %, hand " << 100.0 * right[1] / n[1] << " %)\n";
    }
    if (!a->out.empty()) {
      write_text_file(a->out, placement_model_to_json(model));
      std::cout << "wrote " << a->out << "\n";
    }
  });
}

}  // namespace imuposer::cli
