// Quaternions (wxyz), Euler angles for all six orders, matrices, 6D rotations.
// Functions are free and small, after pymotion's rotations/quat.py.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace puppetry::motion {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Unit quaternion w + xi + yj + zk, stored w first (as MuJoCo and pymotion).
struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};

inline Quat quat_identity() { return {}; }
inline Quat mul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
inline Quat conjugate(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
// For unit quaternions the inverse is the conjugate; this one is exact for any non-zero q.
Quat inverse(const Quat& q);
inline double dot(const Quat& a, const Quat& b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }
inline Quat negate(const Quat& q) { return {-q.w, -q.x, -q.y, -q.z}; }
Quat normalize(const Quat& q);
// Rotates v by unit q (q v q*), without building a matrix.
inline Vec3 rotate(const Quat& q, const Vec3& v) {
  // t = 2 (u × v); v' = v + w t + u × t
  const double tx = 2 * (q.y * v.z() - q.z * v.y()), ty = 2 * (q.z * v.x() - q.x * v.z()),
               tz = 2 * (q.x * v.y() - q.y * v.x());
  return {v.x() + q.w * tx + (q.y * tz - q.z * ty), v.y() + q.w * ty + (q.z * tx - q.x * tz),
          v.z() + q.w * tz + (q.x * ty - q.y * tx)};
}
// Angle of the rotation that takes a to b, in [0, π] radians (sign-invariant).
double angle_between(const Quat& a, const Quat& b);
Quat from_angle_axis(double angle_rad, const Vec3& axis);
// A rotation as one vector: its axis scaled by its angle (radians), the shorter way round; and back.
Vec3 rotation_vector(const Quat& q);
Quat from_rotation_vector(const Vec3& v_rad);
// Shortest-arc rotation taking direction `from` to direction `to`.
Quat from_to(const Vec3& from, const Vec3& to);
// Spherical interpolation along the shorter arc; t in [0, 1].
Quat slerp(const Quat& a, const Quat& b, double t);

Mat3 to_matrix(const Quat& q);
Quat from_matrix(const Mat3& m);
// 6D representation (Zhou et al. 2019): the first two matrix columns, [c0 | c1].
std::array<double, 6> to_6d(const Quat& q);
Quat from_6d(const std::array<double, 6>& d);

// Euler orders name the axes in the order the rotations compose: "ZXY" means R = Rz · Rx · Ry,
// which is how BVH channels "Zrotation Xrotation Yrotation" are read.
struct EulerOrder {
  std::array<int, 3> axes{2, 0, 1};  // 0 = X, 1 = Y, 2 = Z
  static EulerOrder parse(const std::string& text);  // "XYZ" … "ZYX"; throws Error
  std::string name() const;
  bool operator==(const EulerOrder& o) const { return axes == o.axes; }
};
Quat from_euler(const Vec3& angles_rad, const EulerOrder& order);
// Returns the angles (radians, in the order's axis order) of the solution nearest `hint`
// (each angle taken modulo 2π and both Tait-Bryan branches tried), so curves stay continuous.
Vec3 to_euler(const Quat& q, const EulerOrder& order, const Vec3& hint = Vec3::Zero());

// Makes consecutive quaternions lie in the same hemisphere (q and -q are one rotation), in place.
// `stride` is the distance between one joint's quaternions in consecutive frames.
void unroll(Quat* q, size_t count, size_t stride = 1);

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace puppetry::motion
