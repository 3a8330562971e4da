// Edits: each takes a motion and returns a new one; the input is never modified.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "motion/motion.h"

namespace puppetry::motion {

// Mirror partner of every joint (itself when central), from naming conventions: Left/Right,
// L/R prefixes (LHipJoint), _l/_r, .L/.R, -L/-R suffixes. Partners must both exist.
std::vector<int> mirror_map_from_names(const Skeleton& skeleton);
// The same from explicit (left, right) name pairs; joints not named map to themselves. Throws Error.
std::vector<int> mirror_map_from_pairs(const Skeleton& skeleton,
                                       const std::vector<std::pair<std::string, std::string>>& pairs);
// Coordinate axis (0 = X, 1 = Y, 2 = Z) that separates left from right partners in the rest pose.
int lateral_axis(const Skeleton& skeleton, const std::vector<int>& mirror_map);
// The rotation S q S, S the reflection across the plane normal to `axis`: how mirror() turns a
// joint's rotation (linear in q, so it keeps dot products and quaternion signs).
Quat reflect(const Quat& q, int axis);
// Reflects the motion across the plane normal to `axis` and swaps left and right joints, keeping
// the skeleton. Exact for a symmetric skeleton.
Motion mirror(const Motion& motion, const std::vector<int>& mirror_map, int axis);

// Rotates the whole motion by `angle_rad` about the vertical axis through the origin (Y-up frame).
Motion rotate_about_up(const Motion& motion, double angle_rad);
Motion translate(const Motion& motion, const Vec3& offset);
// Frames [first, end). Throws Error on an empty or out-of-range span.
Motion crop(const Motion& motion, int first, int end);
// How many leading frames a jump cuts off from the rest of the clip (CMU's synthetic T-pose
// frames, a rest pose keyed before the take), 0 when it starts smoothly. A jump, within the first
// 10 frames: in one frame the root travels over a quarter of the rest height, or a joint turns
// over 0.5 rad, and over 10× the clip's median step, and the next step is within 3× the median.
int leading_jump_frames(const Motion& motion);
// `b` after `a`; the skeletons must match in names, parents and channels, and so must frame times.
Motion concatenate(const Motion& a, const Motion& b);
// Resamples to `fps` over the same duration: slerp for rotations, lerp for translations.
Motion resample(const Motion& motion, double fps);
Motion reverse(const Motion& motion);
// Removes the named joints. A removed joint's transform folds into its kept descendants (which
// gain position channels if the fold makes them move), so kept joints keep their world poses.
// A joint left without children gets an end site where its first removed child was.
Motion remove_joints(const Motion& motion, const std::vector<std::string>& names);
// A leaf joint `name` appended under `parent`, at rest offset `offset` with an end site as far
// again beyond it, unturned in every frame: a dummy joint, giving a skeleton an effector another
// species has (a human's "tail"). Appended last, so every other joint keeps its index.
Motion add_leaf_joint(const Motion& motion, const std::string& name, int parent, const Vec3& offset);
// Scales every length (offsets, end sites, translations) by `factor`.
Motion rescale(const Motion& motion, double factor);
// Change of basis: every world point p becomes R p (offsets, translations and rotations rotated).
Motion change_basis(const Motion& motion, const Mat3& rotation);
// The same animation on a skeleton whose rest pose (all rotations identity) is frame `frame`'s
// pose: offsets turn into that frame's directions, rotations become relative to it. For rigs
// whose zero pose is not a pose at all (bones exported along their local +Y).
Motion rest_from_frame(const Motion& motion, int frame);
// The same animation on another rig of the same topology (the same joint names and parents, in
// order): each joint's world rotation is the clip's times a fixed rest correction that turns the
// rig's bone directions onto the clip's, so bones point where the clip's point and twists carry
// over; the root's path is scaled by the ratio of the rigs' total bone lengths. Throws Error
// naming the first joint that differs.
Motion pose_onto(const Motion& motion, const Skeleton& rig);
// Sets the root offset so the rest pose stands at the origin with its lowest point on y = 0.
void stand_at_origin(Skeleton& skeleton);

}  // namespace puppetry::motion
