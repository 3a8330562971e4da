#include <charconv>
#include <cmath>

#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/file_io.h"

namespace puppetry::motion {

namespace {

// Fixed six decimals (1e-6 degrees, 1e-6 file units), trailing zeros dropped.
void append_number(std::string& out, double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6);
  if (ec != std::errc()) {  // |v| beyond 1e57: cannot happen for validated motion
    end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  } else {
    while (end[-1] == '0') --end;
    if (end[-1] == '.') --end;
    if (end - buf == 2 && buf[0] == '-' && buf[1] == '0') {
      buf[0] = '0';
      end = buf + 1;
    }
  }
  out.append(buf, end);
}

void append_vec(std::string& out, const Vec3& v) {
  for (int a = 0; a < 3; ++a) {
    out += ' ';
    append_number(out, v[a]);
  }
}

// Writes the hierarchy depth first with an explicit stack: a chain thousands deep must not overflow.
struct Writer {
  const Skeleton& skel;
  std::string out;
  std::vector<int> order;  // joints in the order their channels are written

  void hierarchy() {
    std::vector<std::vector<int>> children(skel.joints.size()), sites(skel.joints.size());
    for (int j = 1; j < skel.joint_count(); ++j) children[skel.joints[j].parent].push_back(j);
    for (size_t e = 0; e < skel.end_sites.size(); ++e) sites[skel.end_sites[e].parent].push_back(static_cast<int>(e));
    struct Step {
      int joint, depth;
      bool closing;
    };
    std::vector<Step> stack = {{0, 0, false}};
    while (!stack.empty()) {
      const Step step = stack.back();
      stack.pop_back();
      const std::string indent(step.depth, '\t');
      if (step.closing) {
        for (int e : sites[step.joint]) {
          out += indent + "\tEnd Site\n" + indent + "\t{\n" + indent + "\t\tOFFSET";
          append_vec(out, skel.end_sites[e].offset);
          out += "\n" + indent + "\t}\n";
        }
        out += indent + "}\n";
        continue;
      }
      const Joint& joint = skel.joints[step.joint];
      out += indent + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + "\n" + indent + "{\n";
      out += indent + "\tOFFSET";
      append_vec(out, joint.offset);
      out += "\n" + indent + "\tCHANNELS " + std::to_string(joint.channels.size());
      for (Channel c : joint.channels) out += std::string(" ") + channel_name(c);
      out += "\n";
      order.push_back(step.joint);
      stack.push_back({step.joint, step.depth, true});
      const std::vector<int>& kids = children[step.joint];
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back({*it, step.depth + 1, false});
    }
  }
};

void check_representable(const Motion& m) {
  for (int j = 0; j < m.joint_count(); ++j) {
    const Joint& joint = m.skeleton.joints[j];
    const bool rot = joint.has_rotation(), pos = joint.has_position();
    if (rot && pos) continue;
    for (int f = 0; f < m.frame_count(); ++f) {
      if (!rot && angle_between(m.rotation(f, j), quat_identity()) > 1e-9)
        throw Error("cannot write BVH: joint '" + joint.name + "' has no rotation channels but rotates at frame " +
                    std::to_string(f));
      if (!pos && (m.translation(f, j) - joint.offset).norm() > 1e-9 * (1 + joint.offset.norm()))
        throw Error("cannot write BVH: joint '" + joint.name + "' has no position channels but moves at frame " +
                    std::to_string(f));
    }
  }
}

}  // namespace

std::string format_bvh(const Motion& m) {
  m.validate();
  check_representable(m);
  Writer w{m.skeleton, {}, {}};
  w.out.reserve(static_cast<size_t>(m.frame_count()) * m.skeleton.total_channels() * 10 + 4096);
  w.out += "HIERARCHY\n";
  w.hierarchy();
  w.out += "MOTION\nFrames: " + std::to_string(m.frame_count()) + "\nFrame Time: ";
  char buf[32];
  w.out.append(buf, std::to_chars(buf, buf + sizeof buf, m.frame_time_s).ptr);  // shortest exact form
  w.out += "\n";

  std::vector<Vec3> hint(m.joint_count(), Vec3::Zero());
  for (int f = 0; f < m.frame_count(); ++f) {
    bool first = true;
    for (int j : w.order) {
      const Joint& joint = m.skeleton.joints[j];
      if (joint.channels.empty()) continue;
      const Vec3 t = m.translation(f, j);
      Vec3 angles = Vec3::Zero();
      if (joint.has_rotation()) {
        angles = to_euler(m.rotation(f, j), joint.rotation_order(), hint[j]);
        hint[j] = angles;
      }
      int r = 0;
      for (Channel c : joint.channels) {
        if (!first) w.out += ' ';
        first = false;
        const int slot = static_cast<int>(c);
        append_number(w.out, slot < 3 ? t[slot] : angles[r++] * kRadToDeg);
      }
    }
    w.out += '\n';
  }
  return std::move(w.out);
}

void write_bvh(const Motion& motion, const std::string& path) { write_file_atomic(path, format_bvh(motion)); }

}  // namespace puppetry::motion
