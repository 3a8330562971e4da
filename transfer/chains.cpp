#include "transfer/chains.h"

#include <algorithm>
#include <cmath>

namespace puppetry::transfer {

namespace {

// Root-first chain of the limb or axial effector `tip`: limbs up to where they leave the body,
// head and tail up to (not including) the root.
std::vector<int> drive_chain(const motion::Skeleton& s, const motion::Effector& e) {
  std::vector<int> chain = (e.role == motion::Role::Head || e.role == motion::Role::Tail) ? s.chain(e.joint, 0)
                                                                                          : s.limb_chain(e.joint);
  if (!chain.empty() && chain.back() == 0) chain.pop_back();
  std::reverse(chain.begin(), chain.end());
  return chain;
}

// Each joint's place along a root-first chain: the bone length from the chain's base to its end
// (the joint's own bone included), over the whole chain's; 1 for the tip.
std::vector<double> chain_fractions(const motion::Skeleton& s, const std::vector<int>& chain) {
  std::vector<double> u(chain.size());
  double total = 0;
  for (size_t i = 0; i < chain.size(); ++i) u[i] = total += s.bone_length(chain[i]);
  for (double& x : u) x = total > 0 ? x / total : 1;
  return u;
}

const motion::Effector* effector(const motion::Roles& roles, int joint) {
  for (const motion::Effector& e : roles.effectors) {
    if (e.joint == joint) return &e;
  }
  return nullptr;
}

// Sign-aligned mean of unit quaternions.
motion::Quat mean_rotation(const std::vector<motion::Quat>& q) {
  motion::Quat ref = q.front();
  for (int pass = 0; pass < 2; ++pass) {
    double w = 0, x = 0, y = 0, z = 0;
    for (motion::Quat r : q) {
      if (motion::dot(r, ref) < 0) r = motion::negate(r);
      w += r.w, x += r.x, y += r.y, z += r.z;
    }
    ref = motion::normalize({w, x, y, z});
  }
  return ref;
}

}  // namespace

// Per target joint, the source joint whose turning it copies (-1: it keeps its rest pose on its parent).
std::vector<int> joint_drivers(const Body& sb, const Body& tb, const Correspondence& c) {
  std::vector<int> driver(tb.skeleton.joint_count(), -1);
  driver[0] = 0;
  for (const EffectorPair& p : c.pairs) {
    // Legs are the IK's, from the target's own rest bend: a human's leg turning does not fit a
    // dog's folded one (copied, the dog's hocks left their joint limits in 16 % of a walk's frames).
    if (p.source < 0 || p.foot) continue;
    const motion::Effector* te = effector(tb.roles, p.target);
    const motion::Effector* se = effector(sb.roles, p.source);
    motion::Effector tfake{p.target, motion::Role::Other, motion::Side::Center, false, ""};
    motion::Effector sfake{p.source, te ? te->role : motion::Role::Other, motion::Side::Center, false, ""};
    const std::vector<int> tc = drive_chain(tb.skeleton, te ? *te : tfake);
    const std::vector<int> sc = drive_chain(sb.skeleton, se ? *se : sfake);
    if (tc.empty() || sc.empty()) continue;
    // By place along the chain (bone length from the root end, as a fraction of the chain's), so
    // a long-spined dog's neck drives a human's neck, not its upper back.
    const std::vector<double> tu = chain_fractions(tb.skeleton, tc), su = chain_fractions(sb.skeleton, sc);
    for (size_t i = 0; i < tc.size(); ++i) {
      if (driver[tc[i]] >= 0) continue;  // a shared spine is driven by the first chain that claims it
      size_t best = 0;
      for (size_t k = 1; k < sc.size(); ++k) {
        if (std::abs(su[k] - tu[i]) < std::abs(su[best] - tu[i])) best = k;
      }
      driver[tc[i]] = sc[best];
    }
  }
  return driver;
}

std::vector<motion::Quat> turns_about_mean(const motion::Poses& poses, const std::vector<motion::Quat>& heading,
                                           const std::vector<bool>& used) {
  const int F = poses.frames, J = poses.joints;
  std::vector<motion::Quat> turns(static_cast<size_t>(F) * J);
  std::vector<motion::Quat> h(F);
  for (int j = 0; j < J; ++j) {
    if (!used[j]) continue;
    for (int f = 0; f < F; ++f) h[f] = motion::mul(motion::conjugate(heading[f]), poses.rotation(f, j));
    const motion::Quat mean_inv = motion::conjugate(mean_rotation(h));
    for (int f = 0; f < F; ++f) turns[static_cast<size_t>(f) * J + j] = motion::normalize(motion::mul(h[f], mean_inv));
  }
  return turns;
}

}  // namespace puppetry::transfer
