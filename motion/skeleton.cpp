#include "motion/skeleton.h"

#include <unordered_set>

#include "motion/error.h"

namespace puppetry::motion {

const char* channel_name(Channel c) {
  static const char* names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  return names[static_cast<int>(c)];
}

bool Joint::has_position() const {
  for (Channel c : channels)
    if (c <= Channel::Zposition) return true;
  return false;
}

bool Joint::has_rotation() const {
  for (Channel c : channels)
    if (c >= Channel::Xrotation) return true;
  return false;
}

EulerOrder Joint::rotation_order() const {
  // Listed rotation axes first, missing ones after (their angles stay zero when written).
  EulerOrder order;
  bool used[3] = {false, false, false};
  int n = 0;
  for (Channel c : channels) {
    if (c < Channel::Xrotation) continue;
    const int axis = static_cast<int>(c) - static_cast<int>(Channel::Xrotation);
    order.axes[n++] = axis;
    used[axis] = true;
  }
  for (int axis = 0; axis < 3; ++axis)
    if (!used[axis]) order.axes[n++] = axis;
  return order;
}

int Skeleton::find(const std::string& name) const {
  for (int j = 0; j < joint_count(); ++j)
    if (joints[j].name == name) return j;
  return -1;
}

std::vector<int> Skeleton::children(int joint) const {
  std::vector<int> out;
  for (int j = joint + 1; j < joint_count(); ++j)
    if (joints[j].parent == joint) out.push_back(j);
  return out;
}

std::vector<int> Skeleton::chain(int from, int ancestor) const {
  std::vector<int> out;
  for (int j = from; j >= 0; j = joints[j].parent) {
    out.push_back(j);
    if (j == ancestor) return out;
  }
  return {};
}

std::vector<int> Skeleton::child_counts() const {
  std::vector<int> count(joints.size(), 0);
  for (const Joint& j : joints)
    if (j.parent >= 0) ++count[j.parent];
  return count;
}

std::vector<int> Skeleton::leaves() const {
  const std::vector<int> count = child_counts();
  std::vector<int> out;
  for (int j = 0; j < joint_count(); ++j)
    if (count[j] == 0) out.push_back(j);
  return out;
}

std::vector<int> Skeleton::limb_chain(int tip) const {
  const std::vector<int> count = child_counts();
  std::vector<int> out;
  for (int j = tip; j > 0; j = joints[j].parent) {
    out.push_back(j);
    if (count[joints[j].parent] > 1) break;
  }
  return out;
}

std::vector<int> Skeleton::end_sites_of(int joint) const {
  std::vector<int> out;
  for (size_t e = 0; e < end_sites.size(); ++e)
    if (end_sites[e].parent == joint) out.push_back(static_cast<int>(e));
  return out;
}

std::vector<int> Skeleton::subtree_points(int joint) const {
  std::vector<int> out = {joint};
  for (size_t k = 0; k < out.size(); ++k) {
    if (out[k] >= joint_count()) continue;
    for (int child : children(out[k])) out.push_back(child);
    for (int e : end_sites_of(out[k])) out.push_back(joint_count() + e);
  }
  return out;
}

int Skeleton::end_site_of(int joint) const {
  for (size_t e = 0; e < end_sites.size(); ++e)
    if (end_sites[e].parent == joint) return static_cast<int>(e);
  return -1;
}

int Skeleton::total_channels() const {
  int n = 0;
  for (const Joint& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

std::vector<Vec3> Skeleton::rest_positions() const {
  std::vector<Vec3> p(joints.size() + end_sites.size());
  for (int j = 0; j < joint_count(); ++j)
    p[j] = joints[j].parent < 0 ? joints[j].offset : p[joints[j].parent] + joints[j].offset;
  for (size_t e = 0; e < end_sites.size(); ++e) p[joints.size() + e] = p[end_sites[e].parent] + end_sites[e].offset;
  return p;
}

void Skeleton::validate() const {
  if (joints.empty()) throw Error("skeleton has no joints");
  std::unordered_set<std::string> names;
  for (int j = 0; j < joint_count(); ++j) {
    const Joint& joint = joints[j];
    if (j == 0 && joint.parent != -1) throw Error("skeleton: the first joint must be the root");
    if (j > 0 && (joint.parent < 0 || joint.parent >= j))
      throw Error("skeleton: joint '" + joint.name + "' must come after its parent");
    if (!names.insert(joint.name).second) throw Error("skeleton: duplicate joint name '" + joint.name + "'");
    if (!joint.offset.allFinite()) throw Error("skeleton: joint '" + joint.name + "' has a non-finite offset");
  }
  for (const EndSite& e : end_sites)
    if (e.parent < 0 || e.parent >= joint_count() || !e.offset.allFinite())
      throw Error("skeleton: invalid end site");
}

}  // namespace puppetry::motion
