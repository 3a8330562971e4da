#include "motion/edit.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "motion/error.h"
#include "motion/normalise.h"

namespace puppetry::motion {

namespace {

std::string with_case_of(const std::string& word, const std::string& model) {
  std::string out = word;
  for (size_t i = 0; i < out.size() && i < model.size(); ++i)
    out[i] = std::isupper(static_cast<unsigned char>(model[i])) ? std::toupper(static_cast<unsigned char>(out[i]))
                                                                 : std::tolower(static_cast<unsigned char>(out[i]));
  return out;
}

bool is_separator(char c) { return c == '_' || c == '.' || c == '-' || c == ' '; }

// Names a left/right partner of `name` could have, most specific convention first.
std::vector<std::string> partner_candidates(const std::string& name) {
  std::vector<std::string> out;
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& [from, to] : {std::pair<const char*, const char*>{"left", "right"}, {"right", "left"}}) {
    const size_t at = lower.find(from);
    if (at != std::string::npos) {
      const std::string model = name.substr(at, std::string(from).size());
      out.push_back(name.substr(0, at) + with_case_of(to, model) + name.substr(at + model.size()));
    }
  }
  auto swap_letter = [](char c) -> char {
    switch (c) {
      case 'L': return 'R';
      case 'R': return 'L';
      case 'l': return 'r';
      case 'r': return 'l';
      default: return 0;
    }
  };
  const size_t n = name.size();
  // Prefix: "L" before an upper-case letter or separator (LHipJoint, L_arm, l_arm).
  if (n >= 2 && swap_letter(name[0]) &&
      (std::isupper(static_cast<unsigned char>(name[1])) || is_separator(name[1])))
    out.push_back(std::string(1, swap_letter(name[0])) + name.substr(1));
  // Suffix: separator then L/R (arm_l, hand.L, leg-R, "foot L").
  if (n >= 2 && swap_letter(name[n - 1]) && is_separator(name[n - 2]))
    out.push_back(name.substr(0, n - 1) + swap_letter(name[n - 1]));
  // Infix: separator, L/R, separator (leg_l_upper).
  for (size_t i = 1; i + 1 < n; ++i)
    if (swap_letter(name[i]) && is_separator(name[i - 1]) && is_separator(name[i + 1]))
      out.push_back(name.substr(0, i) + swap_letter(name[i]) + name.substr(i + 1));
  return out;
}

Vec3 reflect(Vec3 v, int axis) {
  v[axis] = -v[axis];
  return v;
}

bool same_layout(const Skeleton& a, const Skeleton& b) {
  if (a.joint_count() != b.joint_count()) return false;
  for (int j = 0; j < a.joint_count(); ++j)
    if (a.joints[j].name != b.joints[j].name || a.joints[j].parent != b.joints[j].parent ||
        a.joints[j].channels != b.joints[j].channels)
      return false;
  return true;
}

}  // namespace

Quat reflect(const Quat& q, int axis) {
  // S R S with S = reflection across the plane normal to `axis`: keep that axis' component, negate the others.
  Quat r{q.w, -q.x, -q.y, -q.z};
  (&r.x)[axis] = (&q.x)[axis];
  return r;
}

std::vector<int> mirror_map_from_names(const Skeleton& skel) {
  std::vector<int> map(skel.joint_count());
  for (int j = 0; j < skel.joint_count(); ++j) {
    map[j] = j;
    for (const std::string& candidate : partner_candidates(skel.joints[j].name)) {
      const int k = skel.find(candidate);
      if (k >= 0 && k != j) {
        map[j] = k;
        break;
      }
    }
  }
  for (int j = 0; j < skel.joint_count(); ++j)
    if (map[map[j]] != j) map[j] = j;  // one-sided match: leave both unpaired rather than guess
  return map;
}

std::vector<int> mirror_map_from_pairs(const Skeleton& skel,
                                       const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::vector<int> map(skel.joint_count());
  for (int j = 0; j < skel.joint_count(); ++j) map[j] = j;
  for (const auto& [left, right] : pairs) {
    const int a = skel.find(left), b = skel.find(right);
    if (a < 0) throw Error("mirror pair: no joint named '" + left + "'");
    if (b < 0) throw Error("mirror pair: no joint named '" + right + "'");
    if (map[a] != a || map[b] != b) throw Error("mirror pair: '" + left + "' or '" + right + "' is paired twice");
    map[a] = b;
    map[b] = a;
  }
  return map;
}

int lateral_axis(const Skeleton& skel, const std::vector<int>& map) {
  const std::vector<Vec3> rest = skel.rest_positions();
  Vec3 spread = Vec3::Zero();
  for (int j = 0; j < skel.joint_count(); ++j) spread += (rest[j] - rest[map[j]]).cwiseAbs();
  int axis = 0;
  spread.maxCoeff(&axis);
  return spread.maxCoeff() > 0 ? axis : 0;
}

Motion mirror(const Motion& m, const std::vector<int>& map, int axis) {
  if (static_cast<int>(map.size()) != m.joint_count()) throw Error("mirror: the map does not fit the skeleton");
  if (axis < 0 || axis > 2) throw Error("mirror: axis must be 0, 1 or 2");
  Motion out = m;
  for (int f = 0; f < m.frame_count(); ++f)
    for (int j = 0; j < m.joint_count(); ++j) {
      out.rotation(f, j) = reflect(m.rotation(f, map[j]), axis);
      if (m.skeleton.joints[j].has_position()) out.translation(f, j) = reflect(m.translation(f, map[j]), axis);
    }
  return out;
}

Motion rotate_about_up(const Motion& m, double angle_rad) {
  const Quat q = from_angle_axis(angle_rad, Vec3::UnitY());
  Motion out = m;
  for (int f = 0; f < m.frame_count(); ++f) {
    out.rotation(f, 0) = mul(q, m.rotation(f, 0));
    out.translation(f, 0) = rotate(q, m.translation(f, 0));
  }
  return out;
}

Motion translate(const Motion& m, const Vec3& offset) {
  Motion out = m;
  for (int f = 0; f < m.frame_count(); ++f) out.translation(f, 0) += offset;
  if (!m.skeleton.joints[0].has_position()) out.skeleton.joints[0].offset += offset;
  return out;
}

Motion crop(const Motion& m, int first, int end) {
  if (first < 0 || end > m.frame_count() || first >= end)
    throw Error("crop " + std::to_string(first) + ":" + std::to_string(end) + " does not fit a motion of " +
                std::to_string(m.frame_count()) + " frames");
  Motion out;
  out.skeleton = m.skeleton;
  out.frame_time_s = m.frame_time_s;
  const size_t J = m.joint_count();
  out.rotations.assign(m.rotations.begin() + first * J, m.rotations.begin() + end * J);
  out.translations.assign(m.translations.begin() + first * J, m.translations.begin() + end * J);
  return out;
}

int leading_jump_frames(const Motion& m) {
  const int F = m.frame_count(), J = m.joint_count();
  if (F < 4 || J == 0) return 0;
  const double scale = std::max(1e-6, rest_height(m.skeleton));
  // Per frame step: root travel in rest heights, and the largest joint turn in radians.
  std::vector<double> travel(F - 1), turn(F - 1, 0);
  for (int f = 0; f + 1 < F; ++f) {
    travel[f] = (m.root_position(f + 1) - m.root_position(f)).norm() / scale;
    for (int j = 0; j < J; ++j) turn[f] = std::max(turn[f], angle_between(m.rotation(f, j), m.rotation(f + 1, j)));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double usual_travel = median(travel), usual_turn = median(turn);
  int cut = 0;
  for (int f = 0; f < std::min(10, F - 2); ++f) {
    const bool teleport = travel[f] > 0.25 && travel[f] > 10 * usual_travel;
    const bool snap = turn[f] > 0.5 && turn[f] > 10 * usual_turn;
    // … and the take moves on calmly after it (a fast start keeps moving fast).
    const bool calm_after = travel[f + 1] <= 3 * usual_travel + 1e-9 && turn[f + 1] <= 3 * usual_turn + 1e-9;
    if ((teleport || snap) && calm_after) cut = f + 1;
  }
  return cut;
}

Motion concatenate(const Motion& a, const Motion& b) {
  if (!same_layout(a.skeleton, b.skeleton)) throw Error("concatenate: the two motions have different skeletons");
  if (std::abs(a.frame_time_s - b.frame_time_s) > 1e-9)
    throw Error("concatenate: frame times differ; resample one motion first");
  Motion out = a;
  out.rotations.insert(out.rotations.end(), b.rotations.begin(), b.rotations.end());
  out.translations.insert(out.translations.end(), b.translations.begin(), b.translations.end());
  return out;
}

Motion resample(const Motion& m, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw Error("resample: fps must be a positive number");
  const int F = m.frame_count(), J = m.joint_count();
  if (F == 0) {
    Motion out = m;
    out.frame_time_s = 1 / fps;
    return out;
  }
  const double span_s = (F - 1) * m.frame_time_s;
  const int frames = static_cast<int>(std::floor(span_s * fps + 1e-9)) + 1;
  Motion out = rest_motion(m.skeleton, frames, 1 / fps);
  for (int k = 0; k < frames; ++k) {
    const double src = std::min(k / fps / m.frame_time_s, static_cast<double>(F - 1));
    const int i = std::min(static_cast<int>(src), F - 1), i1 = std::min(i + 1, F - 1);
    const double t = src - i;
    for (int j = 0; j < J; ++j) {
      out.rotation(k, j) = slerp(m.rotation(i, j), m.rotation(i1, j), t);
      out.translation(k, j) = (1 - t) * m.translation(i, j) + t * m.translation(i1, j);
    }
  }
  return out;
}

Motion reverse(const Motion& m) {
  Motion out = m;
  const int F = m.frame_count();
  for (int f = 0; f < F; ++f)
    for (int j = 0; j < m.joint_count(); ++j) {
      out.rotation(f, j) = m.rotation(F - 1 - f, j);
      out.translation(f, j) = m.translation(F - 1 - f, j);
    }
  return out;
}

Motion remove_joints(const Motion& m, const std::vector<std::string>& names) {
  const Skeleton& skel = m.skeleton;
  const int J = skel.joint_count(), F = m.frame_count();
  std::vector<bool> removed(J, false);
  for (const std::string& name : names) {
    const int j = skel.find(name);
    if (j < 0) throw Error("remove joints: no joint named '" + name + "'");
    if (j == 0) throw Error("remove joints: cannot remove the root '" + name + "'");
    removed[j] = true;
  }
  std::vector<int> new_index(J, -1);
  Skeleton out_skel;
  for (int j = 0; j < J; ++j) {
    if (removed[j]) continue;
    new_index[j] = out_skel.joint_count();
    Joint joint = skel.joints[j];
    int p = joint.parent;
    while (p >= 0 && removed[p]) {  // fold the removed ancestors' rest offsets into this joint
      joint.offset += skel.joints[p].offset;
      p = skel.joints[p].parent;
    }
    joint.parent = p >= 0 ? new_index[p] : -1;
    out_skel.joints.push_back(joint);
  }
  // Per frame: the kept joint's new local transform is the product along the removed chain.
  std::vector<Quat> rot(static_cast<size_t>(F) * out_skel.joint_count());
  std::vector<Vec3> trans(rot.size());
  std::vector<bool> moves(out_skel.joint_count(), false), turns(out_skel.joint_count(), false);
  for (int f = 0; f < F; ++f)
    for (int j = 0; j < J; ++j) {
      if (removed[j]) continue;
      Quat q = m.rotation(f, j);
      Vec3 t = m.translation(f, j);
      for (int p = skel.joints[j].parent; p >= 0 && removed[p]; p = skel.joints[p].parent) {
        t = m.translation(f, p) + rotate(m.rotation(f, p), t);
        q = mul(m.rotation(f, p), q);
      }
      const size_t i = static_cast<size_t>(f) * out_skel.joint_count() + new_index[j];
      rot[i] = q;
      trans[i] = t;
      const Joint& kept = out_skel.joints[new_index[j]];
      if (!kept.has_position() && (t - kept.offset).norm() > 1e-9 * (1 + kept.offset.norm())) moves[new_index[j]] = true;
      if (!kept.has_rotation() && angle_between(q, quat_identity()) > 1e-9) turns[new_index[j]] = true;
    }
  for (int k = 0; k < out_skel.joint_count(); ++k) {
    auto& ch = out_skel.joints[k].channels;
    if (moves[k]) ch.insert(ch.begin(), {Channel::Xposition, Channel::Yposition, Channel::Zposition});
    if (turns[k]) ch.insert(ch.end(), {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation});
  }
  // End sites: kept joints keep theirs; a joint whose children were all removed gets one.
  for (const EndSite& e : skel.end_sites)
    if (!removed[e.parent]) out_skel.end_sites.push_back({new_index[e.parent], e.offset});
  for (int j = 1; j < J; ++j) {
    const int p = skel.joints[j].parent;
    if (!removed[j] || removed[p]) continue;
    const int np = new_index[p];
    const bool has_child = std::any_of(out_skel.joints.begin(), out_skel.joints.end(),
                                       [&](const Joint& c) { return c.parent == np; });
    if (!has_child && out_skel.end_site_of(np) < 0) out_skel.end_sites.push_back({np, skel.joints[j].offset});
  }
  Motion out;
  out.skeleton = std::move(out_skel);
  out.frame_time_s = m.frame_time_s;
  out.rotations = std::move(rot);
  out.translations = std::move(trans);
  return out;
}

Motion rescale(const Motion& m, double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) throw Error("rescale: the factor must be a positive number");
  Motion out = m;
  for (Joint& j : out.skeleton.joints) j.offset *= factor;
  for (EndSite& e : out.skeleton.end_sites) e.offset *= factor;
  for (Vec3& t : out.translations) t *= factor;
  return out;
}

Motion change_basis(const Motion& m, const Mat3& r) {
  const Quat q = from_matrix(r), qi = conjugate(q);
  Motion out = m;
  for (Joint& j : out.skeleton.joints) j.offset = r * j.offset;
  for (EndSite& e : out.skeleton.end_sites) e.offset = r * e.offset;
  for (Vec3& t : out.translations) t = r * t;
  for (Quat& rot : out.rotations) rot = normalize(mul(mul(q, rot), qi));
  return out;
}

Motion rest_from_frame(const Motion& m, int frame) {
  if (frame < 0 || frame >= m.frame_count()) {
    throw Error("rest frame " + std::to_string(frame) + " is not in a motion of " + std::to_string(m.frame_count()) + " frames");
  }
  const int J = m.joint_count();
  std::vector<Quat> rest_world(J);  // world rotation of every joint in `frame`
  for (int j = 0; j < J; ++j) {
    const int p = m.skeleton.joints[j].parent;
    rest_world[j] = p < 0 ? m.rotation(frame, j) : mul(rest_world[p], m.rotation(frame, j));
  }
  Motion out = m;
  for (int j = 1; j < J; ++j) {
    const Quat& parent = rest_world[m.skeleton.joints[j].parent];
    out.skeleton.joints[j].offset = rotate(parent, m.skeleton.joints[j].offset);
    for (int f = 0; f < m.frame_count(); ++f) out.translation(f, j) = rotate(parent, m.translation(f, j));
  }
  for (EndSite& e : out.skeleton.end_sites) e.offset = rotate(rest_world[e.parent], e.offset);
  for (int f = 0; f < m.frame_count(); ++f) {
    for (int j = 0; j < J; ++j) {
      const int p = m.skeleton.joints[j].parent;
      const Quat local = mul(m.rotation(f, j), conjugate(rest_world[j]));
      out.rotation(f, j) = normalize(p < 0 ? local : mul(rest_world[p], local));
    }
  }
  return out;
}

namespace {

// The rotation that best turns the directions of `from` onto those of `to` (Kabsch, weighted by
// length); one pair: the shortest arc; none: identity.
Quat best_turn(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  if (from.empty()) return quat_identity();
  if (from.size() == 1) return from_to(from[0], to[0]);
  Mat3 h = Mat3::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    const double a = from[i].norm(), b = to[i].norm();
    if (a > 1e-9 && b > 1e-9) h += std::sqrt(a * b) * (from[i] / a) * (to[i] / b).transpose();
  }
  const Eigen::JacobiSVD<Mat3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 d = Mat3::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  return from_matrix(svd.matrixV() * d * svd.matrixU().transpose());
}

double total_bone_length(const Skeleton& s) {
  double sum = 0;
  for (size_t j = 1; j < s.joints.size(); ++j) sum += s.joints[j].offset.norm();
  return sum;
}

}  // namespace

Motion pose_onto(const Motion& m, const Skeleton& rig) {
  const int J = m.joint_count();
  if (rig.joint_count() != J) {
    throw Error("pose onto another rig: it has " + std::to_string(rig.joint_count()) + " joints, the clip " + std::to_string(J));
  }
  for (int j = 0; j < J; ++j) {
    if (rig.joints[j].name != m.skeleton.joints[j].name || rig.joints[j].parent != m.skeleton.joints[j].parent) {
      throw Error("pose onto another rig: joint " + std::to_string(j) + " is " + rig.joints[j].name + " there and " +
                  m.skeleton.joints[j].name + " in the clip (the topologies differ)");
    }
  }
  // correction[j]: turns the rig's rest directions of j's child bones onto the clip's, starting
  // from the parent's, so that a rig resting turned (facing +X, say) turns whole, not at each joint.
  std::vector<Quat> correction(J);
  for (int j = 0; j < J; ++j) {
    const int p = m.skeleton.joints[j].parent;
    const Quat inherited = p < 0 ? quat_identity() : correction[p];
    std::vector<Vec3> from, to;
    for (int c = j + 1; c < J; ++c) {
      if (m.skeleton.joints[c].parent != j) continue;
      from.push_back(rotate(inherited, rig.joints[c].offset));
      to.push_back(m.skeleton.joints[c].offset);
    }
    correction[j] = normalize(mul(best_turn(from, to), inherited));
  }
  const double clip_length = total_bone_length(m.skeleton);
  const double scale = clip_length > 1e-9 ? total_bone_length(rig) / clip_length : 1.0;
  Motion out = rest_motion(rig, m.frame_count(), m.frame_time_s);
  for (int f = 0; f < m.frame_count(); ++f) {
    for (int j = 0; j < J; ++j) {
      const int p = m.skeleton.joints[j].parent;
      const Quat local = mul(m.rotation(f, j), correction[j]);
      out.rotation(f, j) = normalize(p < 0 ? local : mul(conjugate(correction[p]), local));
    }
    out.translation(f, 0) = m.translation(f, 0) * scale;
  }
  return out;
}

void stand_at_origin(Skeleton& s) {
  s.joints[0].offset = Vec3::Zero();
  double lowest = 0;
  for (const Vec3& p : s.rest_positions()) lowest = std::min(lowest, p.y());
  s.joints[0].offset.y() = -lowest;
}

Motion add_leaf_joint(const Motion& m, const std::string& name, int parent, const Vec3& offset) {
  if (parent < 0 || parent >= m.joint_count()) throw Error("add joint '" + name + "': no parent joint " + std::to_string(parent));
  if (m.skeleton.find(name) >= 0) throw Error("add joint '" + name + "': the skeleton has one");
  if (!offset.allFinite()) throw Error("add joint '" + name + "': a non-finite offset");
  Motion out;
  out.skeleton = m.skeleton;
  out.frame_time_s = m.frame_time_s;
  Joint joint;
  joint.name = name, joint.parent = parent, joint.offset = offset;
  joint.channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
  out.skeleton.joints.push_back(joint);
  out.skeleton.end_sites.push_back({m.joint_count(), offset});
  const int J = m.joint_count(), F = m.frame_count();
  out.rotations.reserve(static_cast<size_t>(F) * (J + 1));
  out.translations.reserve(out.rotations.capacity());
  for (int f = 0; f < F; ++f) {
    for (int j = 0; j < J; ++j) out.rotations.push_back(m.rotation(f, j)), out.translations.push_back(m.translation(f, j));
    out.rotations.push_back(quat_identity()), out.translations.push_back(offset);
  }
  return out;
}

}  // namespace puppetry::motion
