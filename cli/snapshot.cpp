// `imuposer snapshot [--body FILE] [--pose POSE.json | --motion M.npz --frame N] [--compare OTHER.json|npz]
//                    [--view front|side|top] [--size WxH] [--gl auto|osmesa|egl] --out IMG.png`
#include <iostream>
#include <sstream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "image_size.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/body/pose_file.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/image_io.h"
#include "imuposer/gl/body_scene.h"
#include "imuposer/gl/renderer.h"
#include "imuposer/motion/amass_frame.h"

namespace imuposer::cli {
namespace {

struct Args {
  std::string body, pose, motion, compare, view = "front", size = "1280x720", gl = "auto", out;
  std::string colour_map = "white-red", shading = "lit", aa = "fxaa", background = "white", eye, target;
  long frame = 0;
  double error_max = 0.5;
  bool no_floor = false, no_shadows = false;
};

// "white", "black", "transparent" or "#rrggbb".
Eigen::Vector4f parse_background(const std::string& t) {
  if (t == "white") return {1, 1, 1, 1};
  if (t == "black") return {0, 0, 0, 1};
  if (t == "transparent") return {1, 1, 1, 0};
  if (t.size() == 7 && t[0] == '#' && t.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos) {
    const unsigned long v = std::stoul(t.substr(1), nullptr, 16);
    return {((v >> 16) & 255) / 255.0f, ((v >> 8) & 255) / 255.0f, (v & 255) / 255.0f, 1.0f};
  }
  throw InputError("--background '" + t + "': expected white, black, transparent or #rrggbb");
}

// "x,y,z" in metres.
Eigen::Vector3d parse_point(const std::string& text, const char* flag) {
  Eigen::Vector3d p;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> p.x() >> c1 >> p.y() >> c2 >> p.z()) || c1 != ',' || c2 != ',' || !in.eof() || !p.allFinite())
    throw InputError(std::string(flag) + " '" + text + "': expected x,y,z in metres");
  return p;
}

// A pose from a JSON pose file or one frame of an AMASS-layout .npz.
Pose load_pose(const std::string& path, long frame, const BodyModel& body) {
  if (lower_extension(path) == ".npz") return read_amass_frame(path, frame);
  return read_pose_file(path, body);
}

void run(const Args& a) {
  int w = 0, h = 0;
  parse_size(a.size, w, h);
  check_output_file(a.out, "--out");
  const View view = parse_view(a.view);
  const GlBackend backend = parse_gl_backend(a.gl);
  const ColourMap map = parse_colour_map(a.colour_map);
  const Eigen::Vector4f background = parse_background(a.background);
  if (!(a.error_max > 0)) throw InputError("--error-max must be positive (metres)");
  if (!a.pose.empty() && !a.motion.empty()) throw CLI::ValidationError("--pose", "give --pose or --motion, not both");
  const BodyModel body = load_body_or_default(a.body);
  const std::string pose_source = !a.motion.empty() ? a.motion : a.pose;
  const Pose pose = pose_source.empty() ? identity_pose(body.joint_count()) : load_pose(pose_source, a.frame, body);
  if (pose.rotations.size() != static_cast<std::size_t>(body.joint_count()))
    throw InputError("the pose has " + std::to_string(pose.rotations.size()) + " joints but the body " +
                     std::to_string(body.joint_count()));
  const double aspect = static_cast<double>(w) / h;
  Scene scene = a.compare.empty() ? compose_bodies(body, {pose}, {}, view, aspect)
                                  : compose_error_pair(body, pose, load_pose(a.compare, a.frame, body), map, 0.0,
                                                       a.error_max, view, aspect);
  if (!a.eye.empty()) scene.camera.eye = parse_point(a.eye, "--eye");
  if (!a.target.empty()) scene.camera.target = parse_point(a.target, "--target");
  if ((scene.camera.eye - scene.camera.target).norm() < 1e-6) throw InputError("--eye and --target must differ");
  scene.background = background;
  scene.shading = a.shading == "unlit" ? Shading::unlit : Shading::lit;
  scene.floor = !a.no_floor;
  scene.shadows = !a.no_shadows;
  RenderSettings settings;
  settings.width = w;
  settings.height = h;
  settings.anti_aliasing = parse_anti_aliasing(a.aa);
  check_size_for(w, h, settings.anti_aliasing);
  Renderer renderer(backend, settings);
  std::cout << "gl: " << renderer.gl_description() << "\n";
  const Image image = renderer.render(scene);
  write_png(background[3] < 1 ? image : image.with_channels(3), a.out);
  std::cout << "wrote " << a.out << " (" << w << "×" << h << ")\n";
}

}  // namespace

void add_snapshot(CLI::App& app) {
  auto* cmd = add_command(app, "snapshot");
  auto a = std::make_shared<Args>();
  add_body_option(*cmd, a->body);
  cmd->add_option("--pose", a->pose, "Pose JSON (default: rest pose)");
  cmd->add_option("--motion", a->motion, "AMASS-layout motion .npz (poses, trans)");
  cmd->add_option("--frame", a->frame, "Frame of --motion (and of an .npz --compare)")->default_val(0);
  cmd->add_option("--compare", a->compare,
                  "Ground truth (pose JSON or motion .npz): draws it beside the body, which is coloured by its error");
  add_view_option(*cmd, a->view);
  cmd->add_option("--eye", a->eye, "Explicit camera position x,y,z (metres; overrides the view's)");
  cmd->add_option("--target", a->target, "Explicit point the camera looks at, x,y,z (metres)");
  add_size_option(*cmd, a->size, "1280x720");
  add_gl_option(*cmd, a->gl);
  add_colour_map_option(*cmd, a->colour_map);
  add_error_max_option(*cmd, a->error_max);
  cmd->add_option("--shading", a->shading, "lit (brightness only, hue kept) | unlit (exact colours)")
      ->check(CLI::IsMember({"lit", "unlit"}))
      ->default_val("lit");
  add_aa_option(*cmd, a->aa);
  cmd->add_option("--background", a->background, "white | black | transparent | #rrggbb")->default_val("white");
  cmd->add_flag("--no-floor", a->no_floor, "Leave out the ground plane");
  cmd->add_flag("--no-shadows", a->no_shadows, "Leave out shadows");
  cmd->add_option("--out", a->out, "Output PNG")->required();
  cmd->callback([a] { run(*a); });
}

}  // namespace imuposer::cli
