// Bodies of other people (issue 32): a family of bodies drawn from one, so that virtual IMUs are
// synthesized on many builds instead of one. Two families:
//
// - proportions (any body in SMPL's schema; the embedded procedural one by default): its skeleton's
//   segments and its girth scaled, the skin following its joints. Stature × U[0.90, 1.10]: relative to the
//   procedural body's 1.70 m, 1.53–1.87 m, from about the 5th percentile of women (≈ 152 cm) to the 95th of
//   men (≈ 187 cm) in ANSUR II (Gordon et al., "2012 Anthropometric Survey of U.S. Army Personnel", 2014;
//   means about 163 cm for women and 176 cm for men). Arm and leg length beyond stature × U[0.96, 1.04]:
//   adults of one height differ in limb length by a few per cent; ±4 % is this project's assumption, not a
//   range fitted to a survey. Girth (every segment's cross-section, not its length)
//   × U[0.88, 1.21]: a circumference grows about as √BMI at one height, and BMI 18.5–35 against 24 gives
//   √(18.5/24) ≈ 0.88 to √(35/24) ≈ 1.21.
// - shapes (a body with shape blend shapes): betas drawn per sequence. An SMPL-family body (unnamed betas,
//   PCA over scans): the first min(10, #B) betas ~ N(0, 1) clipped to ±2. A MakeHuman body (`body convert`
//   of a MakeHuman folder: betas named by their target's path): MakeHuman's macro scheme — gender,
//   muscle and weight each U[0, 1], height U[−1, 1]; each universal-GENDER-young-MUSCLE-WEIGHT target gets
//   gender weight × muscle weight × weight weight (min = max(0, 1 − 2x), average = 1 − |2x − 1|,
//   max = max(0, 2x − 1)), each GENDER-young-averagemuscle-averageweight-{min,max}height target the gender
//   weight × max(0, ∓height); the ethnic targets stay 0.
//
// Every draw takes a fixed count of numbers from the generator, so the same seed gives the same bodies.
#pragma once
#include <Eigen/Core>

#include <random>
#include <string>

#include "imuposer/body/body_model.h"

namespace imuposer {

enum class BodyFamily { fixed, proportions, shapes };
const char* body_family_name(BodyFamily family);
// "fixed", "proportions" or "shapes"; OptionError("bodies") for anything else.
BodyFamily parse_body_family(const std::string& name);

// Factors relative to the body they are applied to.
struct BodyProportions {
  double stature = 1, arm = 1, leg = 1, girth = 1;
};
// Ranges above; four draws.
BodyProportions draw_proportions(std::mt19937_64& rng);

// `body` with its segment lengths × stature (arms × arm, legs × leg as well) and every segment's
// cross-section × stature × girth: each joint moves with its parent's scaled offset, each vertex with the
// joints that skin it (v' = Σ_j w_vj (J'_j + A_j (v − J_j)), A_j scaling along joint j's bone and across it).
// Joints are still the body's regressor applied to the new skin (within a few millimetres of J'); the
// lowest vertex stays at the body's height (feet on its floor).
// Needs SMPL's 24 joints (InputError otherwise).
BodyModel proportioned_body(const BodyModel& body, const BodyProportions& proportions);

// The betas of one draw for `body` (its shape count; 10 draws for an SMPL-family body, 4 for MakeHuman's);
// InputError when the body has no shape blend shapes.
Eigen::VectorXd draw_shape(const BodyModel& body, std::mt19937_64& rng);

// A leg-length factor of `body` shaped by `betas` against the mean shape (hip–ankle distances): how much
// farther its pelvis travels for the same steps.
double leg_length_ratio(const BodyModel& body, const Eigen::VectorXd& betas);

}  // namespace imuposer
