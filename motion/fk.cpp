#include "motion/fk.h"

#include <algorithm>
#include <utility>

#include "motion/error.h"
#include "motion/stats.h"

namespace puppetry::motion {

void forward_kinematics(const Motion& m, Space space, Poses& out) {
  const Skeleton& skel = m.skeleton;
  const int J = skel.joint_count(), E = static_cast<int>(skel.end_sites.size()), F = m.frame_count();
  out.frames = F;
  out.joints = J;
  out.end_sites = E;
  out.positions.resize(static_cast<size_t>(F) * (J + E));
  out.rotations.resize(static_cast<size_t>(F) * J);
  std::vector<int> parent(J);
  for (int j = 0; j < J; ++j) parent[j] = skel.joints[j].parent;
  for (int f = 0; f < F; ++f) {
    const Quat* local = &m.rotations[static_cast<size_t>(f) * J];
    const Vec3* trans = &m.translations[static_cast<size_t>(f) * J];
    Quat* rot = &out.rotations[static_cast<size_t>(f) * J];
    Vec3* pos = &out.positions[static_cast<size_t>(f) * (J + E)];
    rot[0] = local[0];
    pos[0] = space == Space::World ? trans[0] : Vec3::Zero();
    for (int j = 1; j < J; ++j) {
      const int p = parent[j];
      rot[j] = mul(rot[p], local[j]);
      pos[j] = pos[p] + rotate(rot[p], trans[j]);
    }
    for (int e = 0; e < E; ++e) {
      const EndSite& site = skel.end_sites[e];
      pos[J + e] = pos[site.parent] + rotate(rot[site.parent], site.offset);
    }
  }
}

Poses forward_kinematics(const Motion& motion, Space space) {
  Poses out;
  forward_kinematics(motion, space, out);
  return out;
}

double floor_height(const Poses& poses) {
  if (poses.frames == 0) return 0;
  std::vector<double> lowest(poses.frames);
  for (int f = 0; f < poses.frames; ++f) {
    double y = poses.position(f, 0).y();
    for (int i = 0; i < poses.points(); ++i) y = std::min(y, poses.position(f, i).y());
    lowest[f] = y;
  }
  return percentile(std::move(lowest), 0.05);
}

std::vector<DualQuat> to_root_dual_quats(const Motion& motion) {
  const Poses poses = forward_kinematics(motion, Space::RootRelative);
  const int J = motion.joint_count(), F = motion.frame_count();
  std::vector<DualQuat> dq(static_cast<size_t>(F) * J);
  for (int f = 0; f < F; ++f)
    for (int j = 0; j < J; ++j)
      dq[static_cast<size_t>(f) * J + j] = dq_from_rotation_translation(poses.rotation(f, j), poses.position(f, j));
  for (int j = 0; j < J; ++j) dq_unroll(dq.data() + j, F, J);
  return dq;
}

Motion from_root_dual_quats(const Skeleton& skeleton, const std::vector<DualQuat>& dual_quats,
                            const std::vector<Vec3>& root_positions, double frame_time_s) {
  const int J = skeleton.joint_count();
  if (J == 0 || dual_quats.size() % J != 0 || dual_quats.size() / J != root_positions.size())
    throw Error("from_root_dual_quats: " + std::to_string(dual_quats.size()) + " dual quaternions and " +
                std::to_string(root_positions.size()) + " root positions do not fit a " + std::to_string(J) +
                "-joint skeleton");
  const int F = static_cast<int>(root_positions.size());
  Motion m = rest_motion(skeleton, F, frame_time_s);
  std::vector<Quat> global(J);
  std::vector<Vec3> pos(J);
  for (int f = 0; f < F; ++f) {
    for (int j = 0; j < J; ++j) {
      const DualQuat d = dq_normalize(dual_quats[static_cast<size_t>(f) * J + j]);
      global[j] = d.real;
      pos[j] = dq_translation(d);
    }
    m.rotation(f, 0) = normalize(global[0]);
    m.translation(f, 0) = root_positions[f];
    for (int j = 1; j < J; ++j) {
      const int p = skeleton.joints[j].parent;
      const Quat inv_parent = conjugate(global[p]);
      m.rotation(f, j) = normalize(mul(inv_parent, global[j]));
      if (skeleton.joints[j].has_position()) m.translation(f, j) = rotate(inv_parent, pos[j] - pos[p]);
    }
  }
  return m;
}

}  // namespace puppetry::motion
