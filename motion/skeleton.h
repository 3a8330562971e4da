// Skeleton: joint hierarchy, rest offsets, end sites and the BVH channel layout of each joint.
#pragma once
#include <string>
#include <vector>

#include "motion/quat.h"

namespace puppetry::motion {

enum class Channel : unsigned char { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };
const char* channel_name(Channel c);

struct Joint {
  std::string name;
  int parent = -1;                 // index of the parent; -1 for the root only
  Vec3 offset = Vec3::Zero();      // rest translation from the parent, in the file's length unit
  std::vector<Channel> channels;   // as in the file: 0, 3 or 6 entries, positions and rotations in any order
  bool has_position() const;       // any position channel: its local translation is animated
  bool has_rotation() const;
  EulerOrder rotation_order() const;  // rotation channel axes in file order, missing axes after
};

// A leaf marker (BVH "End Site"): a point fixed in its joint's frame; kept so files write back whole.
struct EndSite {
  int parent = -1;
  Vec3 offset = Vec3::Zero();
};

struct Skeleton {
  std::vector<Joint> joints;     // root first, parents before children
  std::vector<EndSite> end_sites;

  int joint_count() const { return static_cast<int>(joints.size()); }
  int find(const std::string& name) const;  // -1 when absent
  std::vector<int> children(int joint) const;
  // Joints from `from` up to (and including) `ancestor`, `from` first; empty if not an ancestor.
  std::vector<int> chain(int from, int ancestor) const;
  // Leaves of the joint tree (joints without child joints), in joint order.
  std::vector<int> leaves() const;
  // Number of child joints of every joint.
  std::vector<int> child_counts() const;
  // A limb read from its tip: `tip` and its ancestors up to the first one whose parent branches
  // (or is the root), tip first. The last joint is the one whose bone leaves the body.
  std::vector<int> limb_chain(int tip) const;
  // Index into end_sites of the first end site of `joint`, or -1.
  int end_site_of(int joint) const;
  // Indices into end_sites of all end sites of `joint`.
  std::vector<int> end_sites_of(int joint) const;
  // `joint`, every joint below it and their end sites, as point indices (joints, then
  // joint_count() + end site, the order of rest_positions() and of FK poses); parents first.
  std::vector<int> subtree_points(int joint) const;
  double bone_length(int joint) const { return joints[joint].offset.norm(); }
  int total_channels() const;
  // World positions of all joints then all end sites with every rotation at identity.
  std::vector<Vec3> rest_positions() const;
  // Throws Error unless parents precede children, the root is unique and names are unique.
  void validate() const;
};

}  // namespace puppetry::motion
