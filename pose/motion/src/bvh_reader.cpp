#include "imuposer/motion/bvh_reader.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

#include "imuposer/core/error.h"
#include "imuposer/motion/motion.h"
#include "token_lines.h"

namespace imuposer {
namespace {

constexpr int kMaxDepth = 512;
constexpr long kMaxFrames = 100'000'000;

struct Cursor {
  const std::vector<TokenLine>& lines;
  const std::string& source;
  std::size_t line = 0, token = 0;

  bool done() const { return line >= lines.size(); }
  std::string where() const {
    return source + ":" + std::to_string(done() ? (lines.empty() ? 1 : lines.back().number) : lines[line].number);
  }
  std::string_view peek() const { return done() ? std::string_view{} : lines[line].tokens[token]; }
  std::string_view next(const char* expected) {
    if (done()) throw InputError(source + ": truncated: expected " + expected + " at the end of the file");
    const std::string_view t = lines[line].tokens[token];
    if (++token >= lines[line].tokens.size()) {
      ++line;
      token = 0;
    }
    return t;
  }
  void expect(std::string_view word) {
    const std::string w = where();
    const std::string_view t = next(std::string(word).c_str());
    if (t != word)
      throw InputError(w + ": expected '" + std::string(word) + "', found '" + std::string(t.substr(0, 40)) + "'");
  }
};

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// See bvh_reader.h: whether non-root position channels hold the joint's local position or a delta.
void choose_position_convention(SkeletonClip& clip) {
  int first = -1;
  for (int f = 0; f < clip.frame_count() && first < 0; ++f)
    if (clip.frame_is_finite(f)) first = f;
  if (first < 0 || clip.channel_count == 0) return;
  const double* v = clip.values.data() + static_cast<std::size_t>(first) * clip.channel_count;
  int position = 0, delta = 0;
  for (const SkeletonJoint& joint : clip.joints) {
    if (joint.parent < 0 || joint.offset.isZero()) continue;
    double to_offset = 0, to_zero = 0;
    bool has = false;
    for (int k = 0; k < 3; ++k) {
      if (joint.translation_values[k] < 0) continue;
      has = true;
      const double x = v[joint.translation_values[k]];
      to_offset += (x - joint.offset[k]) * (x - joint.offset[k]);
      to_zero += x * x;
    }
    if (!has || to_offset == to_zero) continue;
    (to_offset < to_zero ? position : delta) += 1;
  }
  if (position <= delta) return;
  for (SkeletonJoint& joint : clip.joints)
    if (joint.parent >= 0) joint.translation_replaces_offset = true;
}

Eigen::Vector3d read_offset(Cursor& c) {
  c.expect("OFFSET");
  Eigen::Vector3d o;
  for (int k = 0; k < 3; ++k) {
    const std::string w = c.where();
    o[k] = parse_finite(c.next("an OFFSET value"), w);
  }
  return o;
}

void read_channels(Cursor& c, SkeletonJoint& joint, int& channel_count) {
  if (c.peek() != "CHANNELS") return;
  c.next("CHANNELS");
  const std::string w = c.where();
  const long n = parse_count(c.next("a channel count"), 6, w + ": CHANNELS of '" + joint.name + "'");
  std::set<std::string_view> seen;
  for (long k = 0; k < n; ++k) {
    const std::string wk = c.where();
    const std::string_view ch = c.next("a channel name");
    if (ch.size() != 9 || !seen.insert(ch).second)
      throw InputError(wk + ": joint '" + joint.name + "': bad or repeated channel '" + std::string(ch.substr(0, 40)) +
                       "'");
    const int axis = std::tolower(static_cast<unsigned char>(ch[0])) - 'x';
    if (axis < 0 || axis > 2)
      throw InputError(wk + ": joint '" + joint.name + "': unknown channel '" + std::string(ch) + "'");
    if (iequals(ch.substr(1), "position"))
      joint.translation_values[axis] = channel_count;
    else if (iequals(ch.substr(1), "rotation"))
      joint.rotation_product.emplace_back(axis, channel_count);
    else
      throw InputError(wk + ": joint '" + joint.name + "': unknown channel '" + std::string(ch) + "'");
    ++channel_count;
  }
}

}  // namespace

SkeletonClip parse_bvh(std::string_view text, const std::string& source) {
  const std::vector<TokenLine> lines = split_token_lines(text);
  Cursor c{lines, source};
  SkeletonClip clip;
  clip.source = source;
  clip.radians_per_unit = std::numbers::pi / 180.0;
  c.expect("HIERARCHY");
  c.expect("ROOT");

  std::set<std::string> names;
  std::vector<int> stack;  // open joints
  auto open_joint = [&](int parent) {
    const std::string w = c.where();
    std::string name(c.next("a joint name"));
    if (name == "{") throw InputError(w + ": a joint has no name");
    if (!names.insert(name).second) throw InputError(w + ": joint '" + name + "' appears twice");
    c.expect("{");
    SkeletonJoint joint;
    joint.name = std::move(name);
    joint.parent = parent;
    joint.offset = read_offset(c);
    read_channels(c, joint, clip.channel_count);
    clip.joints.push_back(std::move(joint));
    stack.push_back(static_cast<int>(clip.joints.size()) - 1);
    if (stack.size() > kMaxDepth) throw InputError(w + ": joints nested deeper than " + std::to_string(kMaxDepth));
  };
  open_joint(-1);
  while (!stack.empty()) {
    const std::string w = c.where();
    const std::string_view t = c.next("'JOINT', 'End Site' or '}'");
    if (t == "JOINT") {
      open_joint(stack.back());
    } else if (t == "End") {
      c.expect("Site");
      c.expect("{");
      SkeletonJoint end;
      end.name = clip.joints[stack.back()].name + "/end";
      end.parent = stack.back();
      end.offset = read_offset(c);
      c.expect("}");
      if (names.insert(end.name).second) clip.joints.push_back(std::move(end));
    } else if (t == "}") {
      stack.pop_back();
    } else if (t == "ROOT") {
      throw InputError(w + ": a second ROOT (only one skeleton per file is supported)");
    } else {
      throw InputError(w + ": expected 'JOINT', 'End Site' or '}', found '" + std::string(t.substr(0, 40)) + "'");
    }
  }

  c.expect("MOTION");
  std::string w = c.where();
  std::string_view t = c.next("'Frames:'");
  if (t == "Frames")
    c.expect(":");
  else if (t != "Frames:")
    throw InputError(w + ": expected 'Frames:', found '" + std::string(t.substr(0, 40)) + "'");
  w = c.where();
  const long frames = parse_count(c.next("a frame count"), kMaxFrames, w + ": Frames");
  c.expect("Frame");
  w = c.where();
  t = c.next("'Time:'");
  if (t == "Time")
    c.expect(":");
  else if (t != "Time:")
    throw InputError(w + ": expected 'Time:', found '" + std::string(t.substr(0, 40)) + "'");
  w = c.where();
  const double frame_time = parse_finite(c.next("a frame time"), w + ": Frame Time");
  if (!(frame_time > 0)) throw InputError(w + ": Frame Time must be > 0 seconds (frame rate = 1 / Frame Time)");
  {
    char b[48];
    std::snprintf(b, sizeof b, "%g", frame_time);
    check_frame_rate(1.0 / frame_time, w + ": Frame Time " + b + " s");
  }
  clip.fps = 1.0 / frame_time;
  // Writers print the frame time to 6 decimals (0.016667 for 60 Hz): a rate within 0.01 of a whole
  // number is that number.
  if (std::abs(clip.fps - std::round(clip.fps)) < 0.01) clip.fps = std::round(clip.fps);
  if (c.token != 0) throw InputError(c.where() + ": frame values must start on the line after 'Frame Time:'");

  const std::size_t first_frame_line = c.line;
  const std::size_t rows = lines.size() - first_frame_line;
  if (static_cast<long>(rows) != frames)
    throw InputError(source + ": 'Frames: " + std::to_string(frames) + "' but " + std::to_string(rows) +
                     " frame lines follow" + (static_cast<long>(rows) < frames ? " (truncated?)" : ""));
  clip.frame_rows = static_cast<int>(frames);
  clip.values.reserve(rows * static_cast<std::size_t>(clip.channel_count));
  for (std::size_t r = first_frame_line; r < lines.size(); ++r) {
    const TokenLine& line = lines[r];
    const std::string lw = source + ":" + std::to_string(line.number);
    if (line.tokens.size() != static_cast<std::size_t>(clip.channel_count))
      throw InputError(lw + ": frame " + std::to_string(r - first_frame_line) + " has " +
                       std::to_string(line.tokens.size()) + " values, the hierarchy declares " +
                       std::to_string(clip.channel_count) + " channels");
    for (const std::string_view v : line.tokens) clip.values.push_back(parse_number(v, lw));
  }
  choose_position_convention(clip);
  return clip;
}

SkeletonClip read_bvh(const std::string& path) {
  return parse_bvh(read_text_file(path, "BVH file"), path);
}

}  // namespace imuposer
