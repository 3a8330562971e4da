#include <charconv>
#include <cmath>
#include <cstring>
#include <unordered_set>

#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/file_io.h"

namespace puppetry::motion {

namespace {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool is_space(char c) { return is_blank(c) || c == '\n'; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

// Reads tokens and numbers from the text, counting lines for error messages.
class Cursor {
 public:
  Cursor(std::string_view text, const std::string& source)
      : p_(text.data()), end_(text.data() + text.size()), source_(source) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(source_ + ":" + std::to_string(line_) + ": " + what);
  }
  int line() const { return line_; }
  bool at_end() {
    skip_space();
    return p_ == end_;
  }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  void skip_space() {
    while (p_ < end_ && is_space(*p_)) line_ += (*p_++ == '\n');
  }
  void skip_blank() {
    while (p_ < end_ && is_blank(*p_)) ++p_;
  }
  // Next whitespace-delimited token ("" at end of text).
  std::string_view word() {
    skip_space();
    const char* start = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    return {start, static_cast<size_t>(p_ - start)};
  }
  void expect(std::string_view keyword, const char* context) {
    const std::string_view w = word();
    if (!iequals(w, keyword))
      fail("expected '" + std::string(keyword) + "' " + context + ", found " + describe(w));
  }
  // The rest of the current line, trimmed.
  std::string_view rest_of_line() {
    skip_blank();
    const char* start = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    const char* stop = p_;
    while (stop > start && is_blank(stop[-1])) --stop;
    return {start, static_cast<size_t>(stop - start)};
  }
  double number(const char* what) {
    skip_space();
    return parse_number(what);
  }
  long integer(const char* what) {
    skip_space();
    long v = 0;
    const auto [ptr, ec] = std::from_chars(p_, end_, v);
    if (ec != std::errc() || (ptr < end_ && !is_space(*ptr))) fail(std::string("expected ") + what + ", found " + describe(peek_word()));
    p_ = ptr;
    return v;
  }
  // Number on the current line; returns false at the end of the line (or text) instead.
  bool number_on_line(double& value, const char* what) {
    skip_blank();
    if (p_ == end_ || *p_ == '\n') return false;
    value = parse_number(what);
    return true;
  }
  // Consumes the end of the current line; false if something else stands there.
  bool end_line() {
    skip_blank();
    if (p_ == end_) return true;
    if (*p_ != '\n') return false;
    ++p_;
    ++line_;
    return true;
  }
  std::string describe(std::string_view w) const {
    if (w.empty()) return "end of file";
    if (w.size() > 40) w = w.substr(0, 40);
    return "'" + std::string(w) + "'";
  }
  std::string_view peek_next() {
    skip_space();
    return peek_word();
  }
  std::string_view peek_word() const {
    const char* q = p_;
    while (q < end_ && !is_space(*q)) ++q;
    return {p_, static_cast<size_t>(q - p_)};
  }

 private:
  double parse_number(const char* what) {
    double v = 0;
    const auto [ptr, ec] = std::from_chars(p_, end_, v);
    if (ec == std::errc::result_out_of_range) fail(std::string(what) + " out of range: " + describe(peek_word()));
    if (ec != std::errc() || (ptr < end_ && !is_space(*ptr)))
      fail(std::string("expected ") + what + ", found " + describe(peek_word()));
    if (!std::isfinite(v)) fail(std::string(what) + " is not finite: " + describe(peek_word()));
    p_ = ptr;
    return v;
  }

  const char* p_;
  const char* end_;
  int line_ = 1;
  const std::string& source_;
};

Channel parse_channel(Cursor& in) {
  static const char* names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  const std::string_view w = in.word();
  for (int c = 0; c < 6; ++c)
    if (iequals(w, names[c])) return static_cast<Channel>(c);
  in.fail("expected a channel name (Xposition … Zrotation), found " + in.describe(w));
}

// Reads "ROOT name {" / "JOINT name {": the name is the rest of the line (names may hold spaces).
std::string read_joint_name(Cursor& in, const char* keyword) {
  std::string_view name = in.rest_of_line();
  bool brace = false;
  if (!name.empty() && name.back() == '{') {
    name.remove_suffix(1);
    while (!name.empty() && is_blank(name.back())) name.remove_suffix(1);
    brace = true;
  }
  if (name.empty()) in.fail(std::string("expected a joint name after ") + keyword);
  if (!brace) in.expect("{", "after the joint name");
  return std::string(name);
}

void read_hierarchy(Cursor& in, Skeleton& skel) {
  in.expect("HIERARCHY", "at the start of the file");
  in.expect("ROOT", "after HIERARCHY");
  std::unordered_set<std::string> names;
  struct Open {
    int joint;      // joint index, or -1 for an end site
    bool has_offset;
  };
  std::vector<Open> stack;
  auto start_joint = [&](int parent, const char* keyword) {
    std::string name = read_joint_name(in, keyword);
    if (!names.insert(name).second) in.fail("duplicate joint name '" + name + "'");
    Joint j;
    j.name = std::move(name);
    j.parent = parent;
    skel.joints.push_back(std::move(j));
    stack.push_back({skel.joint_count() - 1, false});
  };
  start_joint(-1, "ROOT");
  while (!stack.empty()) {
    const std::string_view w = in.word();
    Open& top = stack.back();
    if (iequals(w, "OFFSET")) {
      Vec3 v;
      for (int a = 0; a < 3; ++a) v[a] = in.number("an OFFSET value");
      if (top.joint >= 0) skel.joints[top.joint].offset = v;
      else skel.end_sites.back().offset = v;
      top.has_offset = true;
    } else if (iequals(w, "CHANNELS")) {
      if (top.joint < 0) in.fail("an End Site has no CHANNELS");
      const long n = in.integer("a channel count");
      if (n < 0 || n > 6) in.fail("channel count must be 0 to 6, found " + std::to_string(n));
      Joint& joint = skel.joints[top.joint];
      if (!joint.channels.empty()) in.fail("second CHANNELS line for joint '" + joint.name + "'");
      bool seen[6] = {};
      for (long c = 0; c < n; ++c) {
        const Channel ch = parse_channel(in);
        if (seen[static_cast<int>(ch)]) in.fail(std::string("channel ") + channel_name(ch) + " listed twice");
        seen[static_cast<int>(ch)] = true;
        joint.channels.push_back(ch);
      }
    } else if (iequals(w, "JOINT")) {
      if (top.joint < 0) in.fail("an End Site cannot contain a JOINT");
      start_joint(top.joint, "JOINT");
    } else if (iequals(w, "End")) {
      if (top.joint < 0) in.fail("an End Site cannot contain an End Site");
      in.expect("Site", "after 'End'");
      in.expect("{", "after 'End Site'");
      skel.end_sites.push_back({top.joint, Vec3::Zero()});
      stack.push_back({-1, false});
    } else if (w == "}") {
      if (!top.has_offset)
        in.fail(top.joint >= 0 ? "joint '" + skel.joints[top.joint].name + "' has no OFFSET" : "End Site has no OFFSET");
      stack.pop_back();
    } else if (iequals(w, "ROOT")) {
      in.fail("a second ROOT is not supported (one skeleton per file); or a '}' is missing");
    } else {
      in.fail("expected OFFSET, CHANNELS, JOINT, End Site or '}', found " + in.describe(w));
    }
  }
}

struct ChannelTarget {
  int joint;
  int slot;  // 0..2 position axis, 3..5 rotation axis
};

// Multiplies q by the rotation of `angle` about one coordinate axis (sparse quaternion product).
inline void mul_axis(Quat& q, int axis, double angle_rad) {
  const double c = std::cos(angle_rad / 2), s = std::sin(angle_rad / 2);
  const Quat a = q;
  switch (axis) {
    case 0: q = {a.w * c - a.x * s, a.w * s + a.x * c, a.y * c + a.z * s, a.z * c - a.y * s}; break;
    case 1: q = {a.w * c - a.y * s, a.x * c - a.z * s, a.w * s + a.y * c, a.z * c + a.x * s}; break;
    default: q = {a.w * c - a.z * s, a.x * c + a.y * s, a.y * c - a.x * s, a.w * s + a.z * c}; break;
  }
}

void read_motion(Cursor& in, Motion& m) {
  if (iequals(in.peek_next(), "ROOT")) in.fail("a second ROOT is not supported (one skeleton per file)");
  in.expect("MOTION", "after the hierarchy");
  std::string_view w = in.word();
  long frames = 0;
  if (iequals(w, "Frames:")) {
    frames = in.integer("a frame count");
  } else if (w.size() > 7 && iequals(w.substr(0, 7), "Frames:")) {
    const auto [ptr, ec] = std::from_chars(w.data() + 7, w.data() + w.size(), frames);
    if (ec != std::errc() || ptr != w.data() + w.size()) in.fail("expected a frame count, found " + in.describe(w));
  } else {
    in.fail("expected 'Frames:', found " + in.describe(w));
  }
  if (frames < 0) in.fail("negative frame count " + std::to_string(frames));
  in.expect("Frame", "(the 'Frame Time:' line)");
  in.expect("Time:", "after 'Frame'");
  m.frame_time_s = in.number("a frame time");
  if (!(m.frame_time_s > 0)) in.fail("frame time must be positive");
  if (!in.end_line()) in.fail("unexpected text after the frame time");

  const Skeleton& skel = m.skeleton;
  const int channels = skel.total_channels();
  std::vector<ChannelTarget> targets;
  for (int j = 0; j < skel.joint_count(); ++j)
    for (Channel c : skel.joints[j].channels) targets.push_back({j, static_cast<int>(c)});

  // A frame needs at least two bytes per value ("0 "): caps what a lying header can allocate.
  const size_t room = channels > 0 ? in.remaining() / (2 * static_cast<size_t>(channels)) + 1 : 1;
  const size_t reserve = std::min(static_cast<size_t>(frames), room) * skel.joints.size();
  m.rotations.reserve(reserve);
  m.translations.reserve(reserve);

  std::vector<double> values(channels);
  for (long f = 0; f < frames; ++f) {
    if (channels > 0) {
      in.skip_space();  // blank lines between frames are tolerated
      if (in.at_end())
        in.fail("file ends after " + std::to_string(f) + " of the " + std::to_string(frames) + " frames declared");
    }
    int n = 0;
    double v;
    while (n < channels && in.number_on_line(v, "a channel value")) values[n++] = v;
    if (n < channels)
      in.fail("frame " + std::to_string(f) + " has " + std::to_string(n) + " values, expected " + std::to_string(channels));
    if (!in.end_line()) in.fail("frame " + std::to_string(f) + " has more than the " + std::to_string(channels) + " values expected");
    // Assemble joints in channel order: positions replace the offset, rotations compose in order.
    const size_t base = m.rotations.size();
    for (const Joint& j : skel.joints) {
      m.rotations.push_back(quat_identity());
      m.translations.push_back(j.offset);
    }
    for (int c = 0; c < channels; ++c) {
      const ChannelTarget& t = targets[c];
      if (t.slot < 3) m.translations[base + t.joint][t.slot] = values[c];
      else mul_axis(m.rotations[base + t.joint], t.slot - 3, values[c] * kDegToRad);
    }
  }
  if (!in.at_end()) in.fail("more frame data than the " + std::to_string(frames) + " frames declared");
}

}  // namespace

Motion parse_bvh(std::string_view text, const std::string& source) {
  Cursor in(text, source);
  Motion m;
  read_hierarchy(in, m.skeleton);
  read_motion(in, m);
  return m;
}

Motion read_bvh(const std::string& path) { return parse_bvh(read_file(path), path); }

}  // namespace puppetry::motion
