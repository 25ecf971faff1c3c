#include "imuposer/motion/asf_amc_reader.h"

#include <map>
#include <numbers>

#include "imuposer/core/error.h"
#include "imuposer/motion/motion.h"
#include "token_lines.h"

namespace imuposer {
namespace {

constexpr long kMaxBones = 10'000;

struct Bone {
  std::string name;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  double length = 0;
  Eigen::Vector3d axis_angles = Eigen::Vector3d::Zero();
  std::string axis_order = "XYZ";
  std::vector<int> dof_axes;  // 0/1/2 rotation x/y/z, 3/4/5 translation x/y/z (root, and "tx" dofs)
  std::vector<std::string> children;
};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& ch : out) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return out;
}

// "rx" → 0, "tz" → 5, "l" (length dof) → −1 (read and ignored); anything else throws.
int dof_axis(std::string_view token, const std::string& where) {
  const std::string t = lower(token);
  if (t.size() == 2 && (t[0] == 'r' || t[0] == 't') && t[1] >= 'x' && t[1] <= 'z')
    return (t[0] == 't' ? 3 : 0) + (t[1] - 'x');
  if (t == "l") return -1;
  throw InputError(where + ": unknown dof '" + std::string(token.substr(0, 40)) + "'");
}

// Rotation of Euler angles applied about fixed axes in `order` ("XYZ" → Rz·Ry·Rx).
Eigen::Matrix3d euler_fixed(const Eigen::Vector3d& radians, const std::string& order, const std::string& where) {
  if (order.size() != 3) throw InputError(where + ": rotation order '" + order + "' is not three of X, Y, Z");
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (const char ch : order) {
    const int a = std::toupper(static_cast<unsigned char>(ch)) - 'X';
    if (a < 0 || a > 2) throw InputError(where + ": rotation order '" + order + "' is not three of X, Y, Z");
    r = axis_rotation(a, radians[a]) * r;
  }
  return r;
}

Eigen::Vector3d read_vector(const TokenLine& line, std::size_t first, const std::string& where) {
  if (line.tokens.size() < first + 3) throw InputError(where + ": expected three numbers");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v[k] = parse_finite(line.tokens[first + k], where);
  return v;
}

// What an ASF file says, before it becomes a joint tree.
struct AsfSkeleton {
  double length_unit = 1.0;
  bool degrees = true;
  Bone root;
  std::vector<Bone> bones;
  std::map<std::string, std::size_t> bone_index;
  std::map<std::string, std::vector<std::string>> hierarchy;  // bone → children, as listed
};

void read_units_line(const std::vector<std::string_view>& t, std::size_t k0, const std::string& where,
                     AsfSkeleton& asf) {
  const std::string key = lower(t[k0]);
  if (key == "length" && t.size() > k0 + 1) {
    asf.length_unit = parse_finite(t[k0 + 1], where + ": units length");
    if (!(asf.length_unit > 0)) throw InputError(where + ": units length must be > 0");
  } else if (key == "angle" && t.size() > k0 + 1) {
    const std::string a = lower(t[k0 + 1]);
    if (a != "deg" && a != "rad")
      throw InputError(where + ": units angle must be deg or rad, found '" + std::string(t[k0 + 1]) + "'");
    asf.degrees = a == "deg";
  }
}

void read_root_line(const TokenLine& line, std::size_t k0, const std::string& where, Bone& root) {
  const std::vector<std::string_view>& t = line.tokens;
  const std::string key = lower(t[k0]);
  if (key == "order") {
    root.dof_axes.clear();
    for (std::size_t k = k0 + 1; k < t.size(); ++k) {
      const int a = dof_axis(t[k], where + ": root order");
      if (a >= 0) root.dof_axes.push_back(a);
    }
  } else if (key == "axis" && t.size() > k0 + 1) {
    root.axis_order = std::string(t[k0 + 1]);
  } else if (key == "position") {
    root.direction = read_vector(line, k0 + 1, where + ": root position");  // kept in `direction`: the root's offset
  } else if (key == "orientation") {
    root.axis_angles = read_vector(line, k0 + 1, where + ": root orientation");
  }
}

// The bone block that starts after `lines[i]` ("begin"); leaves `i` on its "end" line.
void read_bone_block(const std::vector<TokenLine>& lines, std::size_t& i, const std::string& source, AsfSkeleton& asf) {
  Bone bone;
  const int line_of_begin = lines[i].number;
  const std::string at = source + ":" + std::to_string(line_of_begin);
  bool ended = false;
  while (++i < lines.size()) {
    const TokenLine& b = lines[i];
    const std::string bw = source + ":" + std::to_string(b.number);
    const std::string bk = lower(b.tokens[0]);
    if (bk == "end") {
      ended = true;
      break;
    }
    if (bk == "name" && b.tokens.size() > 1)
      bone.name = std::string(b.tokens[1]);
    else if (bk == "direction")
      bone.direction = read_vector(b, 1, bw + ": direction");
    else if (bk == "length" && b.tokens.size() > 1)
      bone.length = parse_finite(b.tokens[1], bw + ": length");
    else if (bk == "axis") {
      bone.axis_angles = read_vector(b, 1, bw + ": axis");
      if (b.tokens.size() > 4) bone.axis_order = std::string(b.tokens[4]);
    } else if (bk == "dof") {
      for (std::size_t k = 1; k < b.tokens.size(); ++k) bone.dof_axes.push_back(dof_axis(b.tokens[k], bw));
    } else if (bk[0] == ':' || bk == "begin") {
      break;
    }
    // id, limits (and their continuation lines), bodymass, cofmass: not needed
  }
  if (!ended) throw InputError(at + ": bone block without 'end' (truncated?)");
  if (bone.name.empty()) throw InputError(at + ": bone without a name");
  if (bone.name == "root" || asf.bone_index.count(bone.name))
    throw InputError(at + ": bone '" + bone.name + "' defined twice");
  if (!(bone.length >= 0)) throw InputError(at + ": bone '" + bone.name + "' has a negative length");
  const double n = bone.direction.norm();
  if (n > 0) bone.direction /= n;
  if (asf.bones.size() >= kMaxBones) throw InputError(source + ": more than " + std::to_string(kMaxBones) + " bones");
  asf.bone_index[bone.name] = asf.bones.size();
  asf.bones.push_back(std::move(bone));
}

// The sections :units, :root, :bonedata and :hierarchy (the others are not needed).
AsfSkeleton read_asf_sections(std::string_view text, const std::string& source) {
  const std::vector<TokenLine> lines = split_token_lines(text, '#');
  AsfSkeleton asf;
  asf.root.name = "root";
  asf.root.dof_axes = {3, 4, 5, 0, 1, 2};
  bool have_bonedata = false, have_hierarchy = false;
  std::string section;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const TokenLine& line = lines[i];
    const std::string where = source + ":" + std::to_string(line.number);
    const std::string_view head = line.tokens[0];
    if (head[0] == ':') {
      section = lower(head);
      if (section == ":bonedata") have_bonedata = true;
      if (section == ":hierarchy") have_hierarchy = true;
      if (line.tokens.size() < 2) continue;
    }
    const std::vector<std::string_view>& t = line.tokens;
    const std::size_t k0 = head[0] == ':' ? 1 : 0;  // ":name VICON" style lines
    if (k0 >= t.size()) continue;
    const std::string key = lower(t[k0]);
    if (section == ":units") {
      read_units_line(t, k0, where, asf);
    } else if (section == ":root") {
      read_root_line(line, k0, where, asf.root);
    } else if (section == ":bonedata") {
      if (key == "begin") read_bone_block(lines, i, source, asf);
    } else if (section == ":hierarchy") {
      if (key == "begin" || key == "end") continue;
      auto& kids = asf.hierarchy[std::string(t[k0])];
      for (std::size_t k = k0 + 1; k < t.size(); ++k) kids.emplace_back(t[k]);
    }
  }
  if (!have_bonedata) throw InputError(source + ": no ':bonedata' section (not an ASF file?)");
  if (!have_hierarchy) throw InputError(source + ": no ':hierarchy' section (truncated?)");
  return asf;
}

// Appends `bone` as a joint; its dof values take the clip's next channel slots in the order ASF lists
// them (AMC lines follow the same order).
int add_joint(SkeletonClip& clip, const Bone& bone, int parent, const Eigen::Vector3d& offset) {
  SkeletonJoint j;
  j.name = bone.name;
  j.parent = parent;
  j.offset = offset;
  j.axis = euler_fixed(bone.axis_angles * clip.radians_per_unit, bone.axis_order,
                       clip.source + ": axis of '" + bone.name + "'");
  // AMC's dof values are applied in their listed order about the bone's axes: M = R_last ⋯ R_first.
  std::vector<std::pair<int, int>> product;
  for (const int a : bone.dof_axes) {
    if (a >= 3)
      j.translation_values[a - 3] = clip.channel_count;
    else
      product.emplace_back(a, clip.channel_count);
    ++clip.channel_count;
  }
  j.rotation_product.assign(product.rbegin(), product.rend());
  clip.joints.push_back(std::move(j));
  return static_cast<int>(clip.joints.size()) - 1;
}

// Joints in depth-first order from the root, a bone's joint at the end of its parent bone, an end
// joint after each leaf bone.
SkeletonClip build_joint_tree(AsfSkeleton& asf, const std::string& source) {
  SkeletonClip clip;
  clip.source = source;
  clip.metres_per_unit = 0.0254 / asf.length_unit;
  clip.radians_per_unit = asf.degrees ? std::numbers::pi / 180.0 : 1.0;
  add_joint(clip, asf.root, -1, asf.root.direction);
  struct Item {
    std::string name;
    int parent_joint;
    const Bone* parent_bone;
  };
  std::vector<Item> todo;
  for (auto it = asf.hierarchy["root"].rbegin(); it != asf.hierarchy["root"].rend(); ++it)
    todo.push_back({*it, 0, nullptr});
  std::map<std::string, bool> placed;
  while (!todo.empty()) {
    Item item = todo.back();
    todo.pop_back();
    const auto found = asf.bone_index.find(item.name);
    if (found == asf.bone_index.end())
      throw InputError(source + ": hierarchy names bone '" + item.name + "', which ':bonedata' does not define");
    if (placed[item.name])
      throw InputError(source + ": bone '" + item.name + "' appears twice in the hierarchy (or in a cycle)");
    placed[item.name] = true;
    const Bone& bone = asf.bones[found->second];
    const Eigen::Vector3d offset = item.parent_bone
                                       ? Eigen::Vector3d(item.parent_bone->direction * item.parent_bone->length)
                                       : Eigen::Vector3d::Zero();
    const int j = add_joint(clip, bone, item.parent_joint, offset);
    const auto kids = asf.hierarchy.find(bone.name);
    if (kids == asf.hierarchy.end() || kids->second.empty()) {
      SkeletonJoint end;
      end.name = bone.name + "/end";
      end.parent = j;
      end.offset = bone.direction * bone.length;
      clip.joints.push_back(std::move(end));
    } else {
      for (auto it = kids->second.rbegin(); it != kids->second.rend(); ++it) todo.push_back({*it, j, &bone});
    }
  }
  return clip;
}

}  // namespace

SkeletonClip parse_asf(std::string_view text, const std::string& source) {
  AsfSkeleton asf = read_asf_sections(text, source);
  return build_joint_tree(asf, source);
}

void parse_amc(std::string_view text, const std::string& source, SkeletonClip& clip) {
  const std::vector<TokenLine> lines = split_token_lines(text, '#');
  // Values of each joint's dof in `values`: [first, first + count).
  std::map<std::string, std::pair<int, int>> slots;
  {
    int next = 0;
    for (std::size_t j = 0; j < clip.joints.size(); ++j) {
      const SkeletonJoint& joint = clip.joints[j];
      int count = static_cast<int>(joint.rotation_product.size());
      for (const int t : joint.translation_values) count += t >= 0;
      if (count > 0) slots[joint.name] = {next, count};
      next += count;
    }
  }
  clip.values.clear();
  std::size_t i = 0;
  while (i < lines.size() && lines[i].tokens[0][0] == ':') {
    const std::string h = lower(lines[i].tokens[0]);
    if (h == ":radians") clip.radians_per_unit = 1.0;
    if (h == ":degrees") clip.radians_per_unit = std::numbers::pi / 180.0;
    ++i;
  }
  // Every frame lists every bone that has dof (":FULLY-SPECIFIED"), once; this also keeps memory
  // proportional to the file's size.
  long expected_frame = -1;
  std::vector<double> frame(clip.channel_count, 0.0);
  std::map<std::string, bool> seen;
  int frames = 0;
  std::string frame_where;
  auto finish_frame = [&] {
    if (expected_frame < 0) return;
    if (seen.size() != slots.size()) {
      std::string missing;
      for (const auto& [name, slot] : slots)
        if (!seen.count(name)) {
          missing = name;
          break;
        }
      throw InputError(frame_where + ": frame " + std::to_string(expected_frame) + " lists " +
                       std::to_string(seen.size()) + " of " + std::to_string(slots.size()) + " bones (no '" + missing +
                       "'; truncated?)");
    }
    clip.values.insert(clip.values.end(), frame.begin(), frame.end());
    ++frames;
  };
  for (; i < lines.size(); ++i) {
    const TokenLine& line = lines[i];
    const std::string where = source + ":" + std::to_string(line.number);
    if (line.tokens.size() == 1 && std::isdigit(static_cast<unsigned char>(line.tokens[0][0]))) {
      const long n = parse_count(line.tokens[0], 1'000'000'000, where + ": frame number");
      finish_frame();
      if (expected_frame >= 0 && n != expected_frame + 1)
        throw InputError(where + ": frame " + std::to_string(n) + " follows frame " + std::to_string(expected_frame) +
                         " (frames must be consecutive)");
      expected_frame = n;
      frame_where = where;
      seen.clear();
      continue;
    }
    if (expected_frame < 0)
      throw InputError(where + ": expected a frame number, found '" + std::string(line.tokens[0].substr(0, 40)) + "'");
    const std::string name(line.tokens[0]);
    const auto slot = slots.find(name);
    if (slot == slots.end())
      throw InputError(where + ": bone '" + name.substr(0, 40) + "' has no dof in the ASF skeleton");
    if (!seen.emplace(name, true).second)
      throw InputError(where + ": bone '" + name + "' appears twice in frame " + std::to_string(expected_frame));
    const auto [first, count] = slot->second;
    if (static_cast<int>(line.tokens.size()) - 1 != count)
      throw InputError(where + ": bone '" + name + "' has " + std::to_string(line.tokens.size() - 1) +
                       " values, its dof needs " + std::to_string(count));
    for (int k = 0; k < count; ++k) frame[first + k] = parse_number(line.tokens[k + 1], where);
  }
  finish_frame();
  clip.frame_rows = frames;
}

SkeletonClip read_asf_amc(const std::string& asf_path, const std::string& amc_path, double fps) {
  check_frame_rate(fps, amc_path);
  SkeletonClip clip = parse_asf(read_text_file(asf_path, "ASF skeleton"), asf_path);
  parse_amc(read_text_file(amc_path, "AMC motion"), amc_path, clip);
  clip.source = amc_path;
  clip.fps = fps;
  return clip;
}

}  // namespace imuposer
