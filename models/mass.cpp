#include "models/mass.h"

#include "motion/quat.h"

namespace puppetry::models {

MassModel mass_model(const Creature& c) {
  const motion::Skeleton& s = c.skeleton;
  const int J = s.joint_count();
  std::vector<std::vector<motion::Vec3>> bones(J);
  for (int j = 1; j < J; ++j) bones[s.joints[j].parent].push_back(s.joints[j].offset);
  for (const motion::EndSite& e : s.end_sites) bones[e.parent].push_back(e.offset);
  MassModel m;
  m.mass_kg.assign(J, 0);
  m.local_com.assign(J, motion::Vec3::Zero());
  double volume_sum = 0;
  for (int j = 0; j < J; ++j) {
    const double r = c.plan.segment_radius_m(s.joints[j].name);
    // A sphere at the joint plus a cylinder per bone; the centre weighted by each part's volume.
    const double sphere = 4.0 / 3.0 * motion::kPi * r * r * r;
    double volume = sphere;
    motion::Vec3 moment = motion::Vec3::Zero();
    for (const motion::Vec3& b : bones[j]) {
      const double cylinder = motion::kPi * r * r * b.norm();
      volume += cylinder;
      moment += cylinder * 0.5 * b;
    }
    m.mass_kg[j] = volume;
    m.local_com[j] = moment / volume;
    volume_sum += volume;
  }
  for (double& mass : m.mass_kg) mass *= c.plan.mass_kg / volume_sum;
  m.total_kg = c.plan.mass_kg;
  return m;
}

motion::Vec3 center_of_mass(const MassModel& model, const motion::Vec3* positions, const motion::Quat* rotations) {
  motion::Vec3 sum = motion::Vec3::Zero();
  for (size_t j = 0; j < model.mass_kg.size(); ++j) {
    sum += model.mass_kg[j] * (positions[j] + motion::rotate(rotations[j], model.local_com[j]));
  }
  return sum / model.total_kg;
}

motion::Vec3 center_of_mass(const MassModel& model, const motion::Poses& poses, int frame) {
  return center_of_mass(model, &poses.position(frame, 0), &poses.rotation(frame, 0));
}

}  // namespace puppetry::models
