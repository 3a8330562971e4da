#include "motion/quat.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "motion/error.h"

namespace puppetry::motion {

Quat inverse(const Quat& q) {
  const double n = dot(q, q);
  return {q.w / n, -q.x / n, -q.y / n, -q.z / n};
}

Quat normalize(const Quat& q) {
  const double n = std::sqrt(dot(q, q));
  if (!(n > 0)) return quat_identity();
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

double angle_between(const Quat& a, const Quat& b) {
  // atan2 of the relative rotation stays exact near zero, where acos(dot) loses half the digits.
  const Quat d = mul(conjugate(normalize(a)), normalize(b));
  return 2 * std::atan2(std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z), std::abs(d.w));
}

Quat from_angle_axis(double angle_rad, const Vec3& axis) {
  const Vec3 n = axis.normalized();
  const double s = std::sin(angle_rad / 2);
  return {std::cos(angle_rad / 2), n.x() * s, n.y() * s, n.z() * s};
}

Vec3 rotation_vector(const Quat& q) {
  const Quat h = q.w < 0 ? negate(q) : q;
  const Vec3 v(h.x, h.y, h.z);
  const double s = v.norm();
  return s > 1e-12 ? (2 * std::atan2(s, h.w) / s) * v : 2 * v;
}

Quat from_rotation_vector(const Vec3& v_rad) {
  const double angle = v_rad.norm();
  return angle > 1e-12 ? from_angle_axis(angle, v_rad / angle) : quat_identity();
}

Quat from_to(const Vec3& from, const Vec3& to) {
  const Vec3 a = from.normalized(), b = to.normalized();
  const double c = a.dot(b);
  if (c < -1 + 1e-12) {  // opposite: any axis perpendicular to a
    Vec3 axis = a.cross(Vec3::UnitX());
    if (axis.squaredNorm() < 1e-12) axis = a.cross(Vec3::UnitY());
    return from_angle_axis(kPi, axis);
  }
  const Vec3 v = a.cross(b);
  return normalize({1 + c, v.x(), v.y(), v.z()});
}

Quat slerp(const Quat& a, const Quat& b_in, double t) {
  Quat b = b_in;
  double c = dot(a, b);
  if (c < 0) {
    b = negate(b);
    c = -c;
  }
  if (c > 1 - 1e-9) {  // nearly equal: lerp is exact enough and avoids 0/0
    return normalize({a.w + t * (b.w - a.w), a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)});
  }
  const double theta = std::acos(c), s = std::sin(theta);
  const double wa = std::sin((1 - t) * theta) / s, wb = std::sin(t * theta) / s;
  return {wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z};
}

Mat3 to_matrix(const Quat& q) {
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
}

Quat from_matrix(const Mat3& m) {
  Eigen::Quaterniond e(m);
  e.normalize();
  return {e.w(), e.x(), e.y(), e.z()};
}

std::array<double, 6> to_6d(const Quat& q) {
  const Mat3 m = to_matrix(q);
  return {m(0, 0), m(1, 0), m(2, 0), m(0, 1), m(1, 1), m(2, 1)};
}

Quat from_6d(const std::array<double, 6>& d) {
  // Gram-Schmidt on the two columns, third by cross product.
  const Vec3 a(d[0], d[1], d[2]), b(d[3], d[4], d[5]);
  const Vec3 c0 = a.normalized();
  const Vec3 c1 = (b - c0 * c0.dot(b)).normalized();
  Mat3 m;
  m.col(0) = c0;
  m.col(1) = c1;
  m.col(2) = c0.cross(c1);
  return from_matrix(m);
}

EulerOrder EulerOrder::parse(const std::string& text) {
  EulerOrder o;
  bool seen[3] = {false, false, false};
  if (text.size() != 3) throw Error("rotation order '" + text + "': expected three letters of X, Y, Z");
  for (int i = 0; i < 3; ++i) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(text[i])));
    if (c < 'X' || c > 'Z' || seen[c - 'X'])
      throw Error("rotation order '" + text + "': expected a permutation of X, Y, Z");
    seen[c - 'X'] = true;
    o.axes[i] = c - 'X';
  }
  return o;
}

std::string EulerOrder::name() const {
  std::string s;
  for (int a : axes) s += static_cast<char>('X' + a);
  return s;
}

Quat from_euler(const Vec3& angles_rad, const EulerOrder& order) {
  Quat q;
  for (int i = 0; i < 3; ++i) {
    const double h = angles_rad[i] / 2;
    Quat r{std::cos(h), 0, 0, 0};
    (&r.x)[order.axes[i]] = std::sin(h);
    q = mul(q, r);
  }
  return q;
}

namespace {

double wrap_near(double angle, double hint) {
  return angle + 2 * kPi * std::round((hint - angle) / (2 * kPi));
}

}  // namespace

Vec3 to_euler(const Quat& q, const EulerOrder& order, const Vec3& hint) {
  const int i = order.axes[0], j = order.axes[1], k = order.axes[2];
  // Even permutations of XYZ have sign +1 (R = Ri Rj Rk): m(i,k) = s·sin(β).
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const Mat3 m = to_matrix(q);
  const double sb = std::clamp(s * m(i, k), -1.0, 1.0);
  Vec3 a;
  a[1] = std::asin(sb);
  if (std::abs(sb) < 1 - 1e-10) {
    a[0] = std::atan2(-s * m(j, k), m(k, k));
    a[2] = std::atan2(-s * m(i, j), m(i, i));
  } else {  // gimbal lock: only α ± γ is defined; keep γ at its hint
    a[2] = hint[2];
    const Quat rest = mul(q, conjugate(mul(from_euler({0, a[1], 0}, order), from_euler({0, 0, a[2]}, order))));
    // rest is a pure rotation about axis i.
    a[0] = 2 * std::atan2((&rest.x)[i], rest.w);
  }
  Vec3 b(a[0] + kPi, kPi - a[1], a[2] + kPi);  // the other Tait-Bryan branch
  for (int c = 0; c < 3; ++c) {
    a[c] = wrap_near(a[c], hint[c]);
    b[c] = wrap_near(b[c], hint[c]);
  }
  return (a - hint).squaredNorm() <= (b - hint).squaredNorm() ? a : b;
}

void unroll(Quat* q, size_t count, size_t stride) {
  for (size_t n = 1; n < count; ++n) {
    Quat& cur = q[n * stride];
    if (dot(cur, q[(n - 1) * stride]) < 0) cur = negate(cur);
  }
}

}  // namespace puppetry::motion
