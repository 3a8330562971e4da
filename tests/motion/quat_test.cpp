#include "motion/dual_quat.h"
#include "motion/error.h"
#include "motion/quat.h"

#include <gtest/gtest.h>

#include <random>

using namespace puppetry::motion;

namespace {

const char* kOrders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

Mat3 axis_matrix(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Vec3::Unit(axis)).toRotationMatrix();
}

Quat random_quat(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return normalize({n(rng), n(rng), n(rng), n(rng)});
}

}  // namespace

TEST(Quat, FromEulerComposesAxisRotationsInChannelOrder) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> a(-kPi, kPi);
  for (const char* name : kOrders) {
    const EulerOrder order = EulerOrder::parse(name);
    for (int i = 0; i < 50; ++i) {
      const Vec3 e(a(rng), a(rng), a(rng));
      const Mat3 expected = axis_matrix(order.axes[0], e[0]) * axis_matrix(order.axes[1], e[1]) * axis_matrix(order.axes[2], e[2]);
      EXPECT_LT((to_matrix(from_euler(e, order)) - expected).norm(), 1e-12) << name;
    }
  }
}

TEST(Quat, EulerRoundTripsInAllSixOrdersIncludingGimbalLock) {
  std::mt19937 rng(2);
  for (const char* name : kOrders) {
    const EulerOrder order = EulerOrder::parse(name);
    for (int i = 0; i < 200; ++i) {
      const Quat q = random_quat(rng);
      const Quat back = from_euler(to_euler(q, order), order);
      EXPECT_LT(angle_between(q, back), 1e-9) << name;
    }
    for (double beta : {kPi / 2, -kPi / 2}) {  // middle angle at ±90°: gimbal lock
      const Quat q = from_euler({0.3, beta, -0.7}, order);
      EXPECT_LT(angle_between(q, from_euler(to_euler(q, order), order)), 1e-7) << name;
    }
  }
}

TEST(Quat, EulerFollowsTheHintAcrossTheWrap) {
  const EulerOrder order = EulerOrder::parse("ZXY");
  const Vec3 unwrapped(200 * kDegToRad, 10 * kDegToRad, -190 * kDegToRad);  // outside (-180, 180]
  const Vec3 got = to_euler(from_euler(unwrapped, order), order, unwrapped + Vec3::Constant(0.01));
  EXPECT_LT((got - unwrapped).norm(), 1e-9);
}

TEST(Quat, ParseRejectsBadOrders) {
  EXPECT_THROW(EulerOrder::parse("XXY"), Error);
  EXPECT_THROW(EulerOrder::parse("XY"), Error);
  EXPECT_THROW(EulerOrder::parse("ABC"), Error);
  EXPECT_EQ(EulerOrder::parse("zxy").name(), "ZXY");
}

TEST(Quat, MultiplyMatchesMatricesAndRotateMatchesMatrix) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Quat a = random_quat(rng), b = random_quat(rng);
    EXPECT_LT((to_matrix(mul(a, b)) - to_matrix(a) * to_matrix(b)).norm(), 1e-12);
    const Vec3 v(0.3, -1.2, 2.5);
    EXPECT_LT((rotate(a, v) - to_matrix(a) * v).norm(), 1e-12);
    EXPECT_LT(angle_between(mul(a, inverse(a)), quat_identity()), 1e-7);
    EXPECT_LT(angle_between(from_matrix(to_matrix(a)), a), 1e-7);
    EXPECT_LT(angle_between(from_6d(to_6d(a)), a), 1e-7);
  }
}

TEST(Quat, SlerpHitsEndpointsAndHalvesTheAngle) {
  const Quat a = from_angle_axis(0.2, Vec3(1, 2, 3)), b = from_angle_axis(1.4, Vec3(-1, 0, 2));
  EXPECT_LT(angle_between(slerp(a, b, 0), a), 1e-7);
  EXPECT_LT(angle_between(slerp(a, b, 1), b), 1e-7);
  const Quat mid = slerp(a, b, 0.5);
  EXPECT_NEAR(angle_between(a, mid), angle_between(a, b) / 2, 1e-9);
  EXPECT_NEAR(angle_between(mid, b), angle_between(a, b) / 2, 1e-9);
  EXPECT_LT(angle_between(slerp(a, negate(b), 0.5), mid), 1e-7);  // takes the short way for -b too
}

TEST(Quat, FromToTurnsOneDirectionIntoAnother) {
  for (const auto& [u, v] : std::vector<std::pair<Vec3, Vec3>>{
           {{1, 0, 0}, {0, 1, 0}}, {{1, 2, 3}, {-3, 0.5, 1}}, {{0, 0, 1}, {0, 0, -1}}, {{1, 1, 0}, {1, 1, 0}}})
    EXPECT_LT((rotate(from_to(u, v), u.normalized()) - v.normalized()).norm(), 1e-9);
}

TEST(Quat, RotationVectorsRoundTripTheShorterWayRound) {
  EXPECT_LT((rotation_vector(from_angle_axis(1.2, Vec3(0, 0, 1))) - Vec3(0, 0, 1.2)).norm(), 1e-12);
  // 200° one way is 160° the other.
  EXPECT_LT((rotation_vector(from_angle_axis(200 * kPi / 180, Vec3(1, 0, 0))) - Vec3(-160 * kPi / 180, 0, 0)).norm(), 1e-12);
  EXPECT_LT((rotation_vector(from_rotation_vector(Vec3(1e-14, 0, 0)))).norm(), 1e-13);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 100; ++i) {
    const Quat q = normalize({n(rng), n(rng), n(rng), n(rng)});
    const Vec3 v = rotation_vector(q);
    EXPECT_LE(v.norm(), kPi + 1e-12);
    EXPECT_LT(angle_between(from_rotation_vector(v), q), 1e-9);
  }
}

TEST(Quat, UnrollMakesNeighboursShareAHemisphere) {
  std::vector<Quat> q;
  for (int i = 0; i < 20; ++i) {
    Quat r = from_angle_axis(0.1 * i, Vec3::UnitY());
    q.push_back(i % 3 == 1 ? negate(r) : r);
  }
  unroll(q.data(), q.size());
  for (size_t i = 1; i < q.size(); ++i) EXPECT_GT(dot(q[i], q[i - 1]), 0);
}

TEST(DualQuat, ComposesLikeRigidTransforms) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n;
  for (int i = 0; i < 100; ++i) {
    const Quat ra = random_quat(rng), rb = random_quat(rng);
    const Vec3 ta(n(rng), n(rng), n(rng)), tb(n(rng), n(rng), n(rng)), p(n(rng), n(rng), n(rng));
    const DualQuat a = dq_from_rotation_translation(ra, ta), b = dq_from_rotation_translation(rb, tb);
    EXPECT_LT((dq_translation(a) - ta).norm(), 1e-12);
    const Vec3 expected = rotate(ra, rotate(rb, p) + tb) + ta;
    EXPECT_LT((dq_transform_point(dq_mul(a, b), p) - expected).norm(), 1e-12);
    EXPECT_LT((dq_transform_point(dq_inverse(a), dq_transform_point(a, p)) - p).norm(), 1e-12);
    // Normalising a scaled, perturbed dual quaternion gives a unit one, orthogonal parts.
    DualQuat noisy = a;
    noisy.real = {a.real.w * 2, a.real.x * 2, a.real.y * 2, a.real.z * 2};
    noisy.dual.w += 0.1;
    const DualQuat u = dq_normalize(noisy);
    EXPECT_NEAR(dot(u.real, u.real), 1, 1e-12);
    EXPECT_NEAR(dot(u.real, u.dual), 0, 1e-12);
  }
}

TEST(DualQuat, UnrollFlipsWholeDualQuaternions) {
  std::vector<DualQuat> d = {dq_from_rotation_translation(from_angle_axis(0.1, Vec3::UnitX()), Vec3(1, 2, 3)),
                             dq_from_rotation_translation(negate(from_angle_axis(0.2, Vec3::UnitX())), Vec3(1, 2, 3))};
  const Vec3 before = dq_translation(d[1]);
  dq_unroll(d.data(), d.size());
  EXPECT_GT(dot(d[0].real, d[1].real), 0);
  EXPECT_LT((dq_translation(d[1]) - before).norm(), 1e-12);
}
