#include "sim/tracking.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <Eigen/Dense>

#include "sim/dynamics.h"
#include "sim/replay.h"

namespace puppetry::sim {

namespace {

// Axis-angle vector taking orientation `from` to `to` (wxyz), in world coordinates.
void orientation_error(const mjtNum* to, const mjtNum* from, mjtNum* out) {
  mjtNum inv[4], diff[4];
  mju_negQuat(inv, from);
  mju_mulQuat(diff, to, inv);
  if (diff[0] < 0) mju_scl(diff, diff, -1, 4);
  mju_quat2Vel(out, diff, 1);
}

// The actuators' servo gains, frame by frame: a leg whose foot is in the air stiffer
// (TrackingOptions::swing_stiffness), and each target's velocity lead (so the servo chases the
// motion's velocity too).
class ServoGains {
 public:
  ServoGains(const Creature& c, mjModel* stepped, const TrackingOptions& o) : m_(stepped), swing_lead_s_(o.swing_lead_s) {
    const int nu = m_->nu;
    kp_.resize(nu), kv_.resize(nu), lead_.resize(nu), stiffest_.assign(nu, 1.0), leg_.assign(nu, -1);
    const double dt = m_->opt.timestep;
    for (int i = 0; i < nu; ++i) {
      kp_[i] = m_->actuator_gainprm[i * mjNGAIN], kv_[i] = -m_->actuator_biasprm[i * mjNBIAS + 2];
      lead_[i] = kp_[i] > 0 ? kv_[i] / kp_[i] : 0;
      const int joint = m_->actuator_trnid[2 * i];
      if (kp_[i] > 0) stiffest_[i] = std::clamp(m_->dof_M0[m_->jnt_dofadr[joint]] / (4 * kp_[i] * dt * dt), 1.0, o.swing_stiffness);
      // The foot whose leg this hinge moves: the one foot below it (hips, and the shoulders'
      // parent, carry several feet and belong to no leg).
      const int body = m_->jnt_bodyid[joint];
      int feet_below = 0;
      for (size_t k = 0; k < c.sole_geom.size(); ++k) {
        if (!in_subtree(m_, m_->geom_bodyid[c.sole_geom[k]], body)) continue;
        ++feet_below;
        leg_[i] = static_cast<int>(k);
      }
      if (feet_below != 1) leg_[i] = -1;
    }
    // The servos' damping as the hinges' own, under semi-implicit Euler (implicit in joint
    // damping): the same forces, but MuJoCo 2.2.2's implicit integrator spends 40 % of a step adding
    // each actuator's dense velocity derivative, and this runs the rollouts 2.8 times as fast.
    m_->opt.integrator = mjINT_EULER;
    own_damping_.resize(nu);
    for (int i = 0; i < nu; ++i) {
      double& damping = m_->dof_damping[m_->jnt_dofadr[m_->actuator_trnid[2 * i]]];
      own_damping_[i] = damping;
      damping += kv_[i];
      m_->actuator_biasprm[i * mjNBIAS + 2] = 0;
    }
  }
  void schedule(const motion::ContactLabels& contacts, int frame) {
    for (int i = 0; i < m_->nu; ++i) {
      const double scale = leg_[i] >= 0 && !contacts.in_contact(leg_[i], frame) ? stiffest_[i] : 1.0;
      m_->actuator_gainprm[i * mjNGAIN] = scale * kp_[i];
      m_->actuator_biasprm[i * mjNBIAS + 1] = -scale * kp_[i];
      m_->dof_damping[m_->jnt_dofadr[m_->actuator_trnid[2 * i]]] = own_damping_[i] + std::sqrt(scale) * kv_[i];
      lead_[i] = (kp_[i] > 0 ? kv_[i] / (std::sqrt(scale) * kp_[i]) : 0) + (scale > 1 ? swing_lead_s_ : 0);
    }
  }
  double lead_s(int actuator) const { return lead_[actuator]; }
  int leg(int actuator) const { return leg_[actuator]; }

 private:
  mjModel* m_;
  double swing_lead_s_;
  std::vector<double> kp_, kv_, lead_, stiffest_, own_damping_;
  std::vector<int> leg_;
};

}  // namespace

struct Tracker::Impl {
  const Creature& c;
  const TrackingOptions o;
  const std::vector<double>* feed_forward;
  const motion::ContactLabels* contacts;
  ModelPtr stepped;
  const mjModel* m;
  DataPtr ref;
  StateTrajectory s;
  ReplayTrace kinematic;
  int substeps = 1, root = 0, nq = 0, nv = 0, nu = 0;
  double leg = 0, mass = 0, inertia = 0, weight = 0;
  std::vector<bool> of_foot;
  std::optional<ServoGains> servo;
  std::vector<mjtNum> jacp, jacr;
  std::vector<double> sole_reach_m;
  std::vector<int> touching;
  mjtNum assist_force[3] = {0, 0, 0}, assist_moment[3] = {0, 0, 0};
  std::vector<double> last_before;  // RolloutPoint::before of the last advance()

  Impl(const Creature& creature, const motion::Motion& motion, const TrackingOptions& options,
       const std::vector<double>* ff, const motion::ContactLabels* labels)
      : c(creature), o(options), feed_forward(ff), contacts(labels) {
    // Whole substeps per frame: the model's time step, shortened so they add up to the frame time
    // exactly (otherwise the simulation falls behind the reference a little every frame).
    const double dt = motion.frame_time_s;
    substeps = std::max(1, static_cast<int>(std::ceil(dt / c.model->opt.timestep - 1e-9)));
    stepped.reset(mj_copyModel(nullptr, c.model.get()));
    stepped->opt.timestep = dt / substeps;
    m = stepped.get();
    ref.reset(mj_makeData(m));
    s = state_trajectory(c, motion, 2);
    kinematic = kinematic_replay(c, motion);
    nq = s.nq, nv = s.nv, nu = m->nu;
    mass = mj_getTotalmass(m);
    weight = mass * 9.81;
    root = c.body_of_joint[0];
    leg = s.frames > 0 ? std::max(0.1, s.qpos[2]) : 0.1;
    if (contacts && (contacts->feet.size() != c.sole_geom.size() || contacts->frames != s.frames)) {
      throw Error("tracking: the contact labels have " + std::to_string(contacts->feet.size()) + " feet and " +
                  std::to_string(contacts->frames) + " frames, the model " + std::to_string(c.sole_geom.size()) + " feet and the motion " +
                  std::to_string(s.frames) + " frames");
    }
    // The body's rotational inertia about its root in the first pose (point masses plus their own
    // inertia), so the root's springs turn a long dog as firmly as a compact human.
    if (s.frames > 0) {
      std::copy_n(s.qpos.data(), nq, ref->qpos);
      mj_kinematics(m, ref.get());
      for (int b = 1; b < m->nbody; ++b) {
        mjtNum arm[3];
        mju_sub3(arm, ref->xipos + 3 * b, ref->xpos + 3 * root);
        inertia += m->body_mass[b] * mju_dot3(arm, arm) + own_inertia(b);
      }
    }
    inertia = std::max(inertia, 1e-6);
    of_foot.assign(m->ngeom, false);
    // A foot's own parts (toes, the paw's capsule) may touch the floor; anything above it may not.
    for (int g = 0; g < m->ngeom; ++g) {
      for (int sole : c.sole_geom) of_foot[g] = of_foot[g] || in_subtree(m, m->geom_bodyid[g], m->geom_bodyid[sole]);
    }
    servo.emplace(c, stepped.get(), o);
    jacp.resize(3 * nv), jacr.resize(3 * nv);
    // How far a sole reaches from its centre: half a flat sole's length (a paw's point carries no moment).
    sole_reach_m.assign(m->ngeom, 0);
    for (int g : c.sole_geom) sole_reach_m[g] = m->geom_type[g] == mjGEOM_CAPSULE || m->geom_type[g] == mjGEOM_BOX ? m->geom_size[3 * g + (m->geom_type[g] == mjGEOM_BOX ? 0 : 1)] : 0;
  }

  double own_inertia(int b) const { return (m->body_inertia[3 * b] + m->body_inertia[3 * b + 1] + m->body_inertia[3 * b + 2]) / 3; }

  // The accelerations (linear, world; angular, world) of a critically damped spring at `omega`
  // (rad/s) pulling the root of `x` onto the root of the reference `r`.
  void root_pull(const mjData* r, const mjData* x, double omega, mjtNum lin[3], mjtNum ang[3]) const {
    mjtNum err[3], w_world[3], w_ref[3];
    for (int i = 0; i < 3; ++i) lin[i] = omega * omega * (r->qpos[i] - x->qpos[i]) + 2 * omega * (r->qvel[i] - x->qvel[i]);
    orientation_error(r->qpos + 3, x->qpos + 3, err);
    // Free-joint angular velocity is in the body frame.
    mju_rotVecMat(w_world, x->qvel + 3, x->xmat + 9 * root);
    mju_rotVecMat(w_ref, r->qvel + 3, x->xmat + 9 * root);
    for (int i = 0; i < 3; ++i) ang[i] = omega * omega * err[i] + 2 * omega * (w_ref[i] - w_world[i]);
  }

  // Virtual model control: the wrench that would pull the root onto its reference, pushed into
  // the floor by the soles that touch it, as hinge torques −Jᵀ·F (added to the feed-forward).
  void balance_with_legs(const mjData* r, mjData* x) {
    touching.clear();
    for (int i = 0; i < x->ncon; ++i) {
      const int g = c.on_floor(x->contact[i]);
      if (g >= 0 && c.foot_of_geom[g] >= 0 && std::find(touching.begin(), touching.end(), g) == touching.end()) touching.push_back(g);
    }
    if (touching.empty()) return;
    mjtNum force[3], moment[3];
    root_pull(r, x, 2 * M_PI * o.balance_hz, force, moment);
    mju_scl3(force, force, mass);
    mju_scl3(moment, moment, inertia);
    // The soles' forces F_k (and, for flat soles, moments M_k: an ankle's torque, a shift of the
    // centre of pressure along the foot) with ΣF_k = force and Σ(p_k − root) × F_k + M_k = moment,
    // least norm with a moment costing as much as the force that makes it at the sole's end.
    const mjtNum* origin = x->xpos + 3 * root;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(6, 6 * touching.size());
    for (size_t k = 0; k < touching.size(); ++k) {
      const int g = touching[k];
      const mjtNum* p = x->geom_xpos + 3 * g;
      const Eigen::Vector3d l(p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]);
      Eigen::Matrix3d cross;
      cross << 0, -l.z(), l.y(), l.z(), 0, -l.x(), -l.y(), l.x(), 0;
      a.block<3, 3>(0, 6 * k).setIdentity();
      a.block<3, 3>(3, 6 * k) = cross;
      a.block<3, 3>(3, 6 * k + 3) = sole_reach_m[g] * Eigen::Matrix3d::Identity();
    }
    Eigen::Matrix<double, 6, 1> wrench;
    wrench << force[0], force[1], force[2], moment[0], moment[1], moment[2];
    const Eigen::MatrixXd aat = a * a.transpose() + 1e-6 * Eigen::MatrixXd::Identity(6, 6);
    const Eigen::VectorXd solution = a.transpose() * aat.ldlt().solve(wrench);
    for (size_t k = 0; k < touching.size(); ++k) {
      const int g = touching[k];
      const Eigen::Vector3d f = solution.segment<3>(6 * k), mo = sole_reach_m[g] * solution.segment<3>(6 * k + 3);
      mj_jac(m, x, jacp.data(), jacr.data(), x->geom_xpos + 3 * g, m->geom_bodyid[g]);
      for (int dof = 6; dof < nv; ++dof) {
        x->qfrc_applied[dof] -= jacp[dof] * f[0] + jacp[nv + dof] * f[1] + jacp[2 * nv + dof] * f[2] +
                                jacr[dof] * mo[0] + jacr[nv + dof] * mo[1] + jacr[2 * nv + dof] * mo[2];
      }
    }
  }

  // The root assist as a harness on every body: the acceleration and angular acceleration that
  // would pull the root onto its reference (springs at assist_hz), given to each body in
  // proportion to its mass and inertia. A spring on the root body alone would have to be weak to
  // stay stable (it is light), and then could not turn a long body.
  void assist_whole_body(const mjData* r, mjData* x) {
    mjtNum acc[3], alpha[3];
    root_pull(r, x, 2 * M_PI * o.assist_hz, acc, alpha);
    mju_zero3(assist_force);
    mju_zero3(assist_moment);
    const mjtNum* origin = x->xpos + 3 * root;
    for (int b = 1; b < m->nbody; ++b) {
      mjtNum arm[3], spin[3], f[3], tq[3], lever[3];
      mju_sub3(arm, x->xipos + 3 * b, origin);
      mju_cross(spin, alpha, arm);
      for (int i = 0; i < 3; ++i) f[i] = m->body_mass[b] * (acc[i] + spin[i]);
      mju_scl3(tq, alpha, own_inertia(b));
      mju_copy3(x->xfrc_applied + 6 * b, f);
      mju_copy3(x->xfrc_applied + 6 * b + 3, tq);
      mju_addTo3(assist_force, f);
      mju_cross(lever, arm, f);
      mju_addTo3(assist_moment, lever);
      mju_addTo3(assist_moment, tq);
    }
  }

  void advance(mjData* x, int f, const double* offset) {
    if (contacts) servo->schedule(*contacts, f);
    for (int k = 0; k < substeps; ++k) {
      const double a = static_cast<double>(k) / substeps;
      // Reference state between frames f and f + 1.
      for (int i = 0; i < nq; ++i) ref->qpos[i] = (1 - a) * s.qpos[static_cast<size_t>(f) * nq + i] + a * s.qpos[static_cast<size_t>(f + 1) * nq + i];
      mju_normalize4(ref->qpos + 3);
      for (int i = 0; i < nv; ++i) ref->qvel[i] = (1 - a) * s.qvel[static_cast<size_t>(f) * nv + i] + a * s.qvel[static_cast<size_t>(f + 1) * nv + i];
      for (int i = 0; i < nu; ++i) x->ctrl[i] = ref->qpos[7 + i] + servo->lead_s(i) * ref->qvel[6 + i] + (offset ? offset[i] : 0);
      mju_zero(x->qfrc_applied, nv);
      if (feed_forward) {
        const size_t H = nv - 6;
        for (size_t i = 0; i < H; ++i) {
          x->qfrc_applied[6 + i] = (1 - a) * (*feed_forward)[f * H + i] + a * (*feed_forward)[(f + 1) * H + i];
        }
      }
      mju_zero(x->xfrc_applied, 6 * m->nbody);
      if (o.balance) balance_with_legs(ref.get(), x);
      if (o.assist) assist_whole_body(ref.get(), x);
      if (k + 1 == substeps) save_to(x, true, last_before);
      mj_step(m, x);
    }
  }

  // The reference pose of frame g in `ref`, with what mj_jac needs (the dofs' motion axes, subtree centres).
  void pose_reference(int g) {
    std::copy_n(&s.qpos[static_cast<size_t>(g) * nq], nq, ref->qpos);
    mj_kinematics(m, ref.get());
    mj_comPos(m, ref.get());
  }

  // Foot k's leg at the posed reference: its actuators, and the servo-target change per meter its
  // sole moves relative to the body (damped least squares: a leg near full stretch should not
  // answer with huge turns). False when no actuator moves that foot alone.
  bool leg_inverse(int k, std::vector<int>& acts, Eigen::MatrixXd& solve) {
    acts.clear();
    for (int i = 0; i < nu; ++i) if (servo->leg(i) == k) acts.push_back(i);
    if (acts.empty()) return false;
    const int g_sole = c.sole_geom[k];
    mj_jac(m, ref.get(), jacp.data(), nullptr, ref->geom_xpos + 3 * g_sole, m->geom_bodyid[g_sole]);
    Eigen::MatrixXd j(3, acts.size());
    for (size_t a = 0; a < acts.size(); ++a) {
      const int dof = m->jnt_dofadr[m->actuator_trnid[2 * acts[a]]];
      for (int r = 0; r < 3; ++r) j(r, a) = jacp[r * nv + dof];
    }
    solve = j.transpose() * (j * j.transpose() + 1e-4 * Eigen::Matrix3d::Identity()).inverse();
    return true;
  }

  void shift_map(int g, double* map) {
    std::fill(map, map + 6 * nu, 0.0);
    pose_reference(g);
    const mjtNum* origin = ref->xpos + 3 * root;
    std::vector<int> acts;
    Eigen::MatrixXd solve;
    for (size_t k = 0; k < c.sole_geom.size(); ++k) {
      if (contacts && !contacts->in_contact(static_cast<int>(k), g)) continue;
      if (!leg_inverse(static_cast<int>(k), acts, solve)) continue;
      const mjtNum* p = ref->geom_xpos + 3 * c.sole_geom[k];
      const Eigen::Vector3d arm(p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]);
      for (int col = 0; col < 6; ++col) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[col % 3] = 1;
        // The foot, seen from the body, moves against the body's twist.
        const Eigen::Vector3d foot_move = col < 3 ? Eigen::Vector3d(-e) : Eigen::Vector3d(-e.cross(arm));
        const Eigen::VectorXd dq = solve * foot_move;
        for (size_t a = 0; a < acts.size(); ++a) map[acts[a] * 6 + col] = dq[a];
      }
    }
  }

  void step_map(int g, double* map) {
    std::fill(map, map + 3 * nu, 0.0);
    if (!contacts) return;
    pose_reference(g);
    std::vector<int> acts;
    Eigen::MatrixXd solve;
    for (size_t k = 0; k < c.sole_geom.size(); ++k) {
      if (contacts->in_contact(static_cast<int>(k), g) || !leg_inverse(static_cast<int>(k), acts, solve)) continue;
      for (int col = 0; col < 3; ++col) {
        const Eigen::VectorXd dq = solve.col(col);
        for (size_t a = 0; a < acts.size(); ++a) map[acts[a] * 3 + col] = dq[a];
      }
    }
  }

  // The state, flat, into `v` (its storage reused: this runs every frame of every rollout), and
  // with `inputs` also what a step reads besides (what the controller left in mjData).
  void save_to(const mjData* d, bool inputs, std::vector<double>& v) const {
    v.clear();
    v.push_back(d->time);
    v.insert(v.end(), d->qpos, d->qpos + nq);
    v.insert(v.end(), d->qvel, d->qvel + nv);
    v.insert(v.end(), d->act, d->act + m->na);
    v.insert(v.end(), d->qacc_warmstart, d->qacc_warmstart + nv);
    if (!inputs) return;
    v.insert(v.end(), d->ctrl, d->ctrl + nu);
    v.insert(v.end(), d->qfrc_applied, d->qfrc_applied + nv);
    v.insert(v.end(), d->xfrc_applied, d->xfrc_applied + 6 * m->nbody);
  }
  // Sets what `v` holds: the state, then the inputs when it has them.
  void set(const std::vector<double>& v, mjData* d) const {
    const double* p = v.data();
    auto take = [&](mjtNum* to, int n) { std::copy_n(p, n, to), p += n; };
    d->time = *p++;
    take(d->qpos, nq), take(d->qvel, nv), take(d->act, m->na), take(d->qacc_warmstart, nv);
    if (p == v.data() + v.size()) return;
    take(d->ctrl, nu), take(d->qfrc_applied, nv), take(d->xfrc_applied, 6 * m->nbody);
  }

  FrameCheck check(const mjData* d, int g, uint8_t* sole_contact) {
    FrameCheck out;
    std::copy_n(&s.qpos[static_cast<size_t>(g) * nq], nq, ref->qpos);
    mj_kinematics(m, ref.get());
    for (size_t j = 0; j < c.body_of_joint.size(); ++j) {
      const int b = c.body_of_joint[j];
      mjtNum diff[3];
      mju_sub3(diff, d->xpos + 3 * b, ref->xpos + 3 * b);
      out.tracking_error_m += mju_norm3(diff) / c.body_of_joint.size();
    }
    for (int i = 0; i < d->ncon && sole_contact; ++i) {
      const int geom = c.on_floor(d->contact[i]);
      if (geom < 0 || c.foot_of_geom[geom] < 0) continue;
      mjtNum wrench[6];
      mj_contactForce(m, d, i, wrench);
      if (wrench[0] > 0.02 * weight) sole_contact[c.foot_of_geom[geom]] = 1;
    }
    mjtNum diff[3], tilt[3];
    mju_sub3(diff, d->xpos + 3 * root, ref->xpos + 3 * root);
    orientation_error(ref->xquat + 4 * root, d->xquat + 4 * root, tilt);
    out.root_error_m = mju_norm3(diff);
    out.tilt_rad = mju_norm3(tilt);
    if (o.assist) return out;
    // Terminations: wandered off, tipped over, or a part other than a sole on the floor where the
    // reference has none there.
    if (out.root_error_m > o.max_root_error * leg) out.failure = "root drifted from the reference";
    else if (out.tilt_rad > o.max_tilt_rad) out.failure = "root tipped over";
    for (int i = 0; i < d->ncon && out.failure.empty(); ++i) {
      const mjContact& con = d->contact[i];
      const int other = c.on_floor(con);
      if (other >= 0 && !of_foot[other] && con.dist < -0.005 && !kinematic.other_touch[g]) {
        const int j = std::find(c.body_of_joint.begin(), c.body_of_joint.end(), m->geom_bodyid[other]) - c.body_of_joint.begin();
        out.failure = "body on the floor (" + (j < static_cast<int>(c.body_of_joint.size()) ? c.mjcf.bodies[j] : "?") + ")";
      }
    }
    if (out.failure.empty() && d->warning[mjWARN_BADQACC].number > 0) out.failure = "the simulation went unstable";
    return out;
  }
};

Tracker::Tracker(const Creature& creature, const motion::Motion& motion, const TrackingOptions& options,
                 const std::vector<double>* feed_forward, const motion::ContactLabels* contacts)
    : impl_(std::make_unique<Impl>(creature, motion, options, feed_forward, contacts)) {}
Tracker::~Tracker() = default;
const mjModel* Tracker::model() const { return impl_->m; }
int Tracker::frames() const { return impl_->s.frames; }
int Tracker::feet() const { return static_cast<int>(impl_->c.sole_geom.size()); }
int Tracker::substeps() const { return impl_->substeps; }
double Tracker::weight_n() const { return impl_->weight; }
double Tracker::leg_length_m() const { return impl_->leg; }
const double* Tracker::reference_qpos(int g) const { return &impl_->s.qpos[static_cast<size_t>(g) * impl_->nq]; }
const double* Tracker::reference_qvel(int g) const { return &impl_->s.qvel[static_cast<size_t>(g) * impl_->nv]; }
DataPtr Tracker::start() {
  impl_->last_before.clear();
  DataPtr d(mj_makeData(impl_->m));
  if (impl_->s.frames > 0) {
    std::copy_n(reference_qpos(0), impl_->nq, d->qpos);
    std::copy_n(reference_qvel(0), impl_->nv, d->qvel);
  }
  mj_forward(impl_->m, d.get());
  return d;
}
RolloutPoint Tracker::save(const mjData* d) const {
  RolloutPoint point{impl_->last_before, {}};
  impl_->save_to(d, false, point.after);
  return point;
}
void Tracker::resume(const RolloutPoint& point, mjData* d) const {
  for (mjWarningStat& w : d->warning) w.number = 0;
  // MuJoCo's derived quantities as the controller saw them: computed before the last step.
  impl_->set(point.before.empty() ? point.after : point.before, d);
  mj_forward(impl_->m, d);
  impl_->set(point.after, d);
}
void Tracker::advance(mjData* d, int f, const double* target_offset_rad) { impl_->advance(d, f, target_offset_rad); }
double Tracker::assist_force_n() const { return impl_->o.assist ? mju_norm3(impl_->assist_force) : 0; }
double Tracker::assist_moment_nm() const { return impl_->o.assist ? mju_norm3(impl_->assist_moment) : 0; }
FrameCheck Tracker::check(const mjData* d, int g, uint8_t* sole_contact) { return impl_->check(d, g, sole_contact); }
void Tracker::body_shift_map(int g, double* map) { impl_->shift_map(g, map); }
void Tracker::step_map(int g, double* map) { impl_->step_map(g, map); }

double off_motion_cost(const Tracker& t, const mjData* d, int g, const FrameCheck& check) {
  const double leg = t.leg_length_m(), speed = std::sqrt(9.81 * leg);
  const double* v = t.reference_qvel(g);
  double lin = 0, ang = 0;
  for (int i = 0; i < 3; ++i) lin += (d->qvel[i] - v[i]) * (d->qvel[i] - v[i]), ang += (d->qvel[3 + i] - v[3 + i]) * (d->qvel[3 + i] - v[3 + i]);
  return check.tracking_error_m / leg + check.root_error_m / leg + check.tilt_rad + 0.3 * std::sqrt(lin) / speed + 0.05 * std::sqrt(ang);
}

void TrackingTrace::reset(int frame_count, int foot_count) {
  frames = frame_count;
  feet = foot_count;
  for (std::vector<double>* v : {&tracking_error_m, &root_error_m, &tilt_rad, &assist_force_n, &assist_moment_nm}) v->assign(frames, 0);
  sole_contact.assign(static_cast<size_t>(frames) * feet, 0);
}

TrackingTrace track(const Creature& c, const motion::Motion& motion, const TrackingOptions& o,
                    const std::vector<double>* feed_forward, const motion::ContactLabels* contacts) {
  Tracker tracker(c, motion, o, feed_forward, contacts);
  TrackingTrace t;
  t.reset(tracker.frames(), tracker.feet());
  t.weight_n = tracker.weight_n();
  t.survived_frames = t.frames;
  if (t.frames < 2) return t;
  DataPtr d = tracker.start();
  const auto start = std::chrono::steady_clock::now();
  int advanced = 0;
  for (int f = 0; f + 1 < t.frames && t.failure.empty(); ++f, ++advanced) {
    tracker.advance(d.get(), f);
    const int g = f + 1;
    t.assist_force_n[g] = tracker.assist_force_n();
    t.assist_moment_nm[g] = tracker.assist_moment_nm();
    const FrameCheck check = tracker.check(d.get(), g, &t.sole_contact[static_cast<size_t>(g) * t.feet]);
    t.tracking_error_m[g] = check.tracking_error_m;
    t.root_error_m[g] = check.root_error_m;
    t.tilt_rad[g] = check.tilt_rad;
    if (!check.failure.empty()) t.failure = check.failure, t.survived_frames = g;
  }
  // check() ends an unassisted rollout there; an assisted one runs on, and says so here.
  if (d->warning[mjWARN_BADQACC].number > 0 && t.failure.empty()) {
    t.failure = "the simulation went unstable";
    t.survived_frames = std::min(t.survived_frames, t.frames - 1);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.steps_per_second = seconds > 0 ? static_cast<double>(advanced) * tracker.substeps() / seconds : 0;
  return t;
}

}  // namespace puppetry::sim
