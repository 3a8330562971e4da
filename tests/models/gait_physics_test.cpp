// Physical sense by construction: the centre of mass stays over the feet when the motion is
// quasi-static, and joints stay inside the body plan's limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "models/creature.h"
#include "models/gait.h"
#include "models/mass.h"
#include "motion/fk.h"

namespace puppetry {
namespace {

using Point = std::pair<double, double>;  // (x, z) on the floor

double cross(const Point& o, const Point& a, const Point& b) {
  return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
}

// Convex hull, counter-clockwise (monotone chain).
std::vector<Point> hull(std::vector<Point> p) {
  std::sort(p.begin(), p.end());
  if (p.size() < 3) return p;
  std::vector<Point> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Signed distance of q inside the convex polygon (positive inside).
double inside_distance(const std::vector<Point>& poly, const Point& q) {
  double d = 1e9;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Point& a = poly[i];
    const Point& b = poly[(i + 1) % poly.size()];
    const double len = std::hypot(b.first - a.first, b.second - a.second);
    d = std::min(d, cross(a, b, q) / len);
  }
  return d;
}

// The floor points of a planted foot: the sole point the gait places, and everything below it
// (a biped's ankle, toe and toe tip), projected onto the floor.
std::vector<Point> sole_points(const models::Creature& c, int leg, const motion::Poses& poses, int frame) {
  const motion::Skeleton& s = c.skeleton;
  std::vector<int> points = {c.legs[leg].tip};
  for (size_t k = 0; k < points.size(); ++k) {
    if (points[k] >= s.joint_count()) continue;
    for (int child : s.children(points[k])) points.push_back(child);
    for (int e : s.end_sites_of(points[k])) points.push_back(s.joint_count() + e);
  }
  std::vector<Point> out;
  for (int p : points) out.push_back({poses.position(frame, p).x(), poses.position(frame, p).z()});
  return out;
}

struct QuasiStatic {
  std::string creature, gait;
  double until_s;  // the motion is quasi-static up to here (a sitting biped falls back onto the floor)
};

class CentreOfMass : public ::testing::TestWithParam<QuasiStatic> {};

TEST_P(CentreOfMass, StaysOverTheSupportPolygon) {
  const QuasiStatic& tc = GetParam();
  const models::Creature c = models::load_creature(tc.creature);
  models::GaitOptions o;
  o.gait = tc.gait;
  o.seconds = 6;
  const models::GaitResult r = models::generate_gait(c, o);
  const motion::Poses poses = motion::forward_kinematics(r.motion);
  const models::MassModel mass = models::mass_model(c);
  double worst = 1e9;
  for (int f = 0; f < std::min(r.motion.frame_count(), static_cast<int>(tc.until_s * 60)); ++f) {
    const double t = f / 60.0;
    std::vector<Point> support;
    for (size_t i = 0; i < c.legs.size(); ++i) {
      for (const auto& [on, off] : r.summary.stances_s[i]) {
        if (t < on || t > off) continue;
        const std::vector<Point> sole = sole_points(c, static_cast<int>(i), poses, f);
        support.insert(support.end(), sole.begin(), sole.end());
      }
    }
    const motion::Vec3 com = models::center_of_mass(mass, poses, f);
    worst = std::min(worst, inside_distance(hull(support), {com.x(), com.z()}));
  }
  EXPECT_GT(worst, 0.005) << "the centre of mass came within " << worst << " m of the support's edge";
}

INSTANTIATE_TEST_SUITE_P(Builtin, CentreOfMass,
                         ::testing::Values(QuasiStatic{"human", "idle", 6}, QuasiStatic{"human", "sit", 1.6},
                                           QuasiStatic{"dog", "idle", 6}, QuasiStatic{"dog", "sit", 6},
                                           QuasiStatic{"hexapod", "idle", 6}, QuasiStatic{"hexapod", "wave", 6}),
                         [](const auto& info) { return info.param.creature + "_" + info.param.gait; });

TEST(MassModel, SumsToThePlanMassAndSitsNearTheBody) {
  for (const std::string& name : models::builtin_creature_names()) {
    const models::Creature c = models::load_creature(name);
    const models::MassModel m = models::mass_model(c);
    double sum = 0;
    for (double kg : m.mass_kg) sum += kg;
    EXPECT_NEAR(sum, c.plan.mass_kg, 1e-9) << name;
    const motion::Poses rest = motion::forward_kinematics(motion::rest_motion(c.skeleton, 1, 1.0 / 60));
    const motion::Vec3 com = models::center_of_mass(m, rest, 0);
    EXPECT_GT(com.y(), 0.5 * c.leg_length_m) << name;  // above the knees: the trunk is the heavy part
    EXPECT_LT(std::abs(com.x()), 1e-9) << name;        // left-right symmetric
  }
}

// Six seconds of a built-in gait, with its summary.
models::GaitResult six_seconds_of(const models::Creature& c, const std::string& gait) {
  models::GaitOptions o;
  o.gait = gait;
  o.seconds = 6;
  return models::generate_gait(c, o);
}

class JointLimits : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(JointLimits, EveryGaitStaysInsideThePlan) {
  const models::Creature c = models::load_creature(GetParam().first);
  const motion::Motion m = six_seconds_of(c, GetParam().second).motion;
  for (const auto& [name, limit] : c.plan.limits) {
    const int j = c.skeleton.find(name);
    const motion::EulerOrder order = c.skeleton.joints[j].rotation_order();
    motion::Vec3 hint = motion::Vec3::Zero();
    for (int f = 0; f < m.frame_count(); ++f) {
      hint = motion::to_euler(m.rotation(f, j), order, hint);
      for (int k = 0; k < 3; ++k) {
        const int axis = order.axes[k];
        const std::array<double, 2>& range = axis == 0 ? limit.x_deg : axis == 1 ? limit.y_deg : limit.z_deg;
        const double deg = hint[k] * motion::kRadToDeg;
        ASSERT_GE(deg, range[0] - 0.5) << name << " axis " << "xyz"[axis] << " frame " << f;
        ASSERT_LE(deg, range[1] + 0.5) << name << " axis " << "xyz"[axis] << " frame " << f;
      }
    }
  }
}

std::vector<std::pair<std::string, std::string>> creature_gaits() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& c : models::builtin_creature_names()) {
    for (const models::GaitSpec& g : models::gaits_for(models::load_creature(c).plan.kind)) out.push_back({c, g.name});
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Builtin, JointLimits, ::testing::ValuesIn(creature_gaits()),
                         [](const auto& info) { return info.param.first + "_" + info.param.second; });

// The body rises and sinks without jerks: lowered under the legs' reach along a smooth curve (a
// moving mean over a moving minimum left a kink at every footfall, 33-80 g·√(g/leg) of jerk).
class BodyJerk : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(BodyJerk, StaysSmallInEveryGait) {
  const models::Creature c = models::load_creature(GetParam().first);
  const motion::Motion m = six_seconds_of(c, GetParam().second).motion;
  const double h = m.frame_time_s, unit = 9.81 * std::sqrt(9.81 / c.leg_length_m);
  double worst = 0;
  for (int f = 2; f + 1 < m.frame_count(); ++f) {
    const double jerk = m.translation(f + 1, 0).y() - 3 * m.translation(f, 0).y() + 3 * m.translation(f - 1, 0).y() -
                        m.translation(f - 2, 0).y();
    worst = std::max(worst, std::abs(jerk) / (h * h * h) / unit);
  }
  EXPECT_LT(worst, 12.0);
}

INSTANTIATE_TEST_SUITE_P(Builtin, BodyJerk, ::testing::ValuesIn(creature_gaits()),
                         [](const auto& info) { return info.param.first + "_" + info.param.second; });

// A run's and a trot's body falls freely between footfalls: in flight, the root's vertical
// acceleration is gravity's (the legs still swing, so the centre of mass is validate's to judge).
TEST(Bounce, InFlightTheBodyFallsAtG) {
  for (const auto& [creature, gait] : {std::pair<const char*, const char*>{"human", "run"}, {"dog", "trot"}, {"human", "jog"}}) {
    SCOPED_TRACE(std::string(creature) + " " + gait);
    const models::GaitResult r = six_seconds_of(models::load_creature(creature), gait);
    const motion::Motion& m = r.motion;
    const double h = m.frame_time_s;
    std::vector<double> error;
    for (int f = 1; f + 1 < m.frame_count(); ++f) {
      bool airborne = true;
      for (const auto& stances : r.summary.stances_s)
        for (const auto& [on, off] : stances) airborne = airborne && !((f - 1) * h <= off && (f + 1) * h >= on);
      if (!airborne) continue;
      const double accel = (m.translation(f + 1, 0).y() - 2 * m.translation(f, 0).y() + m.translation(f - 1, 0).y()) / (h * h);
      error.push_back(std::abs(accel + 9.81));
    }
    ASSERT_GT(error.size(), 5u) << "no flight to judge";
    std::sort(error.begin(), error.end());
    EXPECT_LT(error[error.size() / 2], 1.0) << "median |a + g| in flight, m/s², over " << error.size() << " frames";
  }
}

}  // namespace
}  // namespace puppetry
