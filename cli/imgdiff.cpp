// `imuposer imgdiff A.png B.png [--threshold T] [--max-fraction F] [--diff OUT.png]`
// Exit 0: within tolerance; 1: different (prints the differing fraction and the largest difference);
// 2: unreadable, or different sizes.
#include <iostream>

#include "command_table.h"
#include "common_options.h"
#include "commands.h"
#include "imuposer/core/error.h"
#include "imuposer/core/image_diff.h"
#include "imuposer/core/image_io.h"

namespace imuposer::cli {

void add_imgdiff(CLI::App& app) {
  auto* cmd = add_command(app, "imgdiff");
  struct Args {
    std::string a, b, diff;
    ImageDiffTolerance tol;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("A", a->a, "First image")->required();
  cmd->add_option("B", a->b, "Second image")->required();
  cmd->add_option("--threshold", a->tol.threshold, "A pixel differs when a channel differs by more than this (0–255)")
      ->check(CLI::Range(0, 255))
      ->default_val(a->tol.threshold);
  cmd->add_option("--max-fraction", a->tol.max_fraction, "Largest share of differing pixels that still matches (0–1)")
      ->check(finite_range(0.0, 1.0))
      ->default_val(a->tol.max_fraction);
  cmd->add_option("--diff", a->diff, "Write a picture of the differences here (when they differ)");
  cmd->callback([a] {
    Image ia, ib;
    try {
      ia = read_png(a->a);
      ib = read_png(a->b);
      if (ia.width != ib.width || ia.height != ib.height)
        throw InputError("sizes differ: " + a->a + " is " + std::to_string(ia.width) + "×" + std::to_string(ia.height) +
                         ", " + a->b + " is " + std::to_string(ib.width) + "×" + std::to_string(ib.height));
    } catch (const InputError& e) {
      std::cerr << "imuposer: error: " << e.what() << "\n";
      throw CLI::RuntimeError(2);
    }
    const ImageDiff d = compare_images(ia, ib, a->tol.threshold);
    std::cout << "differing " << d.fraction * 100 << "% of pixels (" << d.differing << "), largest difference "
              << d.largest << " (threshold " << a->tol.threshold << ", max " << a->tol.max_fraction * 100 << "%)\n";
    if (d.within(a->tol)) return;
    if (!a->diff.empty()) write_png(difference_image(ia, ib, a->tol.threshold), a->diff);
    throw CLI::RuntimeError(1);
  });
}

}  // namespace imuposer::cli
