#include "motion/dual_quat.h"

#include <cmath>

namespace puppetry::motion {

namespace {
Quat scaled(const Quat& q, double s) { return {q.w * s, q.x * s, q.y * s, q.z * s}; }
Quat added(const Quat& a, const Quat& b) { return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z}; }
}  // namespace

DualQuat dq_from_rotation_translation(const Quat& rotation, const Vec3& translation) {
  const Quat t{0, translation.x(), translation.y(), translation.z()};
  return {rotation, scaled(mul(t, rotation), 0.5)};
}

Vec3 dq_translation(const DualQuat& d) {
  const Quat t = mul(scaled(d.dual, 2), conjugate(d.real));
  return {t.x, t.y, t.z};
}

DualQuat dq_mul(const DualQuat& a, const DualQuat& b) {
  return {mul(a.real, b.real), added(mul(a.real, b.dual), mul(a.dual, b.real))};
}

DualQuat dq_inverse(const DualQuat& d) { return {conjugate(d.real), conjugate(d.dual)}; }

DualQuat dq_normalize(const DualQuat& d) {
  const double n = std::sqrt(dot(d.real, d.real));
  if (!(n > 0)) return {};
  const Quat r = scaled(d.real, 1 / n);
  Quat du = scaled(d.dual, 1 / n);
  du = added(du, scaled(r, -dot(r, du)));  // remove the component along the real part
  return {r, du};
}

Vec3 dq_transform_point(const DualQuat& d, const Vec3& p) { return rotate(d.real, p) + dq_translation(d); }

void dq_unroll(DualQuat* d, size_t count, size_t stride) {
  for (size_t n = 1; n < count; ++n) {
    DualQuat& cur = d[n * stride];
    if (dot(cur.real, d[(n - 1) * stride].real) < 0) cur = {negate(cur.real), negate(cur.dual)};
  }
}

}  // namespace puppetry::motion
