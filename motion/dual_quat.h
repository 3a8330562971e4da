// Dual quaternions [real wxyz | dual wxyz] for rigid transforms, after pymotion's dual_quat.py.
#pragma once
#include "motion/quat.h"

namespace puppetry::motion {

struct DualQuat {
  Quat real;                 // rotation
  Quat dual{0, 0, 0, 0};     // ½ t · real
};

DualQuat dq_from_rotation_translation(const Quat& rotation, const Vec3& translation);
Vec3 dq_translation(const DualQuat& d);
DualQuat dq_mul(const DualQuat& a, const DualQuat& b);
// Inverse of a unit dual quaternion (the rigid inverse transform).
DualQuat dq_inverse(const DualQuat& d);
// Unit real part and a dual part orthogonal to it: the nearest rigid transform.
DualQuat dq_normalize(const DualQuat& d);
Vec3 dq_transform_point(const DualQuat& d, const Vec3& p);
// Sign continuity over time (d and -d are one transform), in place, `stride` apart.
void dq_unroll(DualQuat* d, size_t count, size_t stride = 1);

}  // namespace puppetry::motion
