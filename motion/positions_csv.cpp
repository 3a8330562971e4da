#include "motion/positions_csv.h"

#include <charconv>

#include "motion/fk.h"

namespace puppetry::motion {

std::string point_name(const Skeleton& skel, int point) {
  if (point < skel.joint_count()) return skel.joints[point].name;
  const int e = point - skel.joint_count();
  const int parent = skel.end_sites[e].parent;
  int nth = 1;
  for (int k = 0; k < e; ++k) nth += skel.end_sites[k].parent == parent;
  return skel.joints[parent].name + "_end" + (nth > 1 ? std::to_string(nth) : "");
}

std::string format_positions_csv(const Motion& m) {
  const Poses poses = forward_kinematics(m);
  std::vector<std::string> names(poses.points());
  for (int i = 0; i < poses.points(); ++i) {
    names[i] = point_name(m.skeleton, i);
    if (names[i].find_first_of(",\"") != std::string::npos) {  // RFC 4180 quoting
      std::string quoted = "\"";
      for (char c : names[i]) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
      names[i] = quoted + "\"";
    }
  }
  std::string out = "frame,joint,x,y,z\n";
  out.reserve(out.size() + static_cast<size_t>(poses.frames) * poses.points() * 48);
  char buf[32];
  for (int f = 0; f < poses.frames; ++f)
    for (int i = 0; i < poses.points(); ++i) {
      out.append(buf, std::to_chars(buf, buf + sizeof buf, f).ptr);
      out += ',';
      out += names[i];
      const Vec3& p = poses.position(f, i);
      for (int a = 0; a < 3; ++a) {
        out += ',';
        out.append(buf, std::to_chars(buf, buf + sizeof buf, p[a], std::chars_format::fixed, 7).ptr);
      }
      out += '\n';
    }
  return out;
}

}  // namespace puppetry::motion
