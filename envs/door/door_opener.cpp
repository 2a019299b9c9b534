#include "envs/door/door_opener.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "envs/door/door_env.h"

namespace rv::envs {

namespace {

// Where the palm site holds the handle, in the latch body's frame: the handle
// runs along +x at y = -0.15, the palm rests on it near its end and the
// fingers hook around its far side.
constexpr double kGrasp[3] = {0.14, -0.175, -0.015};
constexpr double kAbove = 0.09;                 // m above the grasp while approaching
constexpr double kAboveReached = 0.025;         // m from the point above: lower the palm
constexpr double kGraspReached = 0.015;         // m from the grasp: close the fingers,
constexpr double kPressed = 0.1;                // or when the palm already turns the latch (rad),
constexpr int kDescendSteps = 10;               // or after this many steps
constexpr int kCloseSteps = 5;
constexpr double kHookFlex = 0.5, kHookCurl = 0.5;  // finger joints while approaching
constexpr double kGripFlex = 1.2, kGripCurl = 1.4;  // finger joints around the handle
constexpr double kThumbAway[2] = {-1.0, 1.2};   // THJ4, THJ3 once open: folded, off the handle
constexpr double kDistalRatio = 1.14;           // J0 follows J1 (the T_*J1c tendons)
constexpr double kTurnGoal = 1.5;               // rad of latch the hand rolls towards
constexpr double kTurnLead = 0.5;               // rad the hand rolls ahead of the latch
constexpr double kTurned = 1.4;                 // the bolt clears the frame post past ~1.2 rad
constexpr double kSwingGoal = 1.5;              // rad of hinge the hand pulls towards
constexpr double kLead = 0.3;                   // rad the goal runs ahead of the hinge
constexpr double kLetGo = 0.6;                  // hinge angle at which the hand lets go
constexpr double kStepAside = 0.2;              // m away from the hinge axis after letting go
// After letting go the door has stalled when, kStallSteps or more into the
// phase, it turns slower than kStallSpeed (rad/s) short of kSwingGoal. The
// recovery's waypoints are in the door body's frame (free edge at x = -0.25,
// front face at y = -0.05, back face at y = 0.05, latch axis at z = -0.025).
constexpr int kStallSteps = 5;
constexpr double kStallSpeed = 0.2;
constexpr double kBeyondEdge[3] = {-0.45, -0.2, -0.15};
constexpr double kBehindEdge[3] = {-0.45, 0.2, -0.15};
constexpr double kBehindDoor[3] = {-0.15, 0.2, -0.15};
constexpr double kPushPoint[3] = {-0.15, -0.1, -0.15};
constexpr double kWaypointReached = 0.06;       // m, or
constexpr int kWaypointSteps = 40;              // steps on the way to a waypoint
constexpr double kMaxCorrection = 0.08;         // m of palm error the servos pull on
constexpr double kApproachTime = 0.15;          // s: the palm closes its error at this rate
constexpr double kReachSpeed = 2.0;             // m/s: but no faster while reaching,
constexpr double kPullSpeed = 1.1;              // and pulling,
constexpr double kReleaseSpeed = 1.1;           // and stepping aside
constexpr double kIntegralGain = 0.05, kIntegralLimit = 0.3;
constexpr double kTurnWeight = 0.3;             // orientation against position (m per rad)
constexpr double kPullWeight = 0.03;            // (pulling: the roll only, loosely)

int require(const mjModel& m, mjtObj type, const char* name) {
  int id = mj_name2id(&m, type, name);
  if (id < 0) throw std::logic_error(fmt::format("door opener: the model has no `{}`", name));
  return id;
}

void rotation_about(const double axis[3], double angle, double r[9]) {
  double q[4];
  mju_axisAngle2Quat(q, axis, angle);
  mju_quat2Mat(r, q);
}

// p = anchor + r (p - anchor).
void rotate_point(const double r[9], const double anchor[3], double p[3]) {
  double v[3], w[3];
  mju_sub3(v, p, anchor);
  mju_rotVecMat(w, v, r);
  mju_add3(p, w, anchor);
}

// The rotation from `r` to `target` as axis times angle (small angles), world frame.
void orientation_error(const double r[9], const double target[9], double e[3]) {
  mju_zero3(e);
  for (int k = 0; k < 3; ++k) {
    double a[3] = {r[k], r[3 + k], r[6 + k]}, b[3] = {target[k], target[3 + k], target[6 + k]}, c[3];
    mju_cross(c, a, b);
    mju_addToScl3(e, c, 0.5);
  }
}

// The action in [-1, 1] that makes position servo `i` hold its joint at `q`
// (force = gain ctrl - kp q, so ctrl = kp q / gain).
double servo_action(const mjModel& m, int i, double q) {
  double kp = -m.actuator_biasprm[mjNBIAS * i + 1], gain = m.actuator_gainprm[mjNGAIN * i];
  double lo = m.actuator_ctrlrange[2 * i], hi = m.actuator_ctrlrange[2 * i + 1];
  return std::clamp((kp / gain * q - 0.5 * (lo + hi)) / (0.5 * (hi - lo)), -1.0, 1.0);
}

}  // namespace

DoorOpener::DoorOpener(const mjModel& m)
    : grasp_site_(require(m, mjOBJ_SITE, "S_grasp")),
      latch_body_(require(m, mjOBJ_BODY, "latch")),
      hinge_joint_(require(m, mjOBJ_JOINT, "door_hinge")),
      latch_joint_(require(m, mjOBJ_JOINT, "latch")),
      door_body_(require(m, mjOBJ_BODY, "door")),
      hinge_qpos_(m.jnt_qposadr[hinge_joint_]),
      latch_qpos_(m.jnt_qposadr[latch_joint_]),
      hinge_dof_(m.jnt_dofadr[hinge_joint_]) {
  const char* arm[] = {"ARTz", "ARRx", "ARRy", "ARRz", "WRJ1", "WRJ0"};
  for (int k = 0; k < 6; ++k) arm_joints_[k] = require(m, mjOBJ_JOINT, arm[k]);
  thumb_joints_ = {require(m, mjOBJ_JOINT, "THJ4"), require(m, mjOBJ_JOINT, "THJ3")};
  joint_actuator_.assign(m.njnt, -1);
  for (int i = 0; i < m.nu; ++i) {
    if (m.actuator_trntype[i] != mjTRN_JOINT || m.actuator_biastype[i] != mjBIAS_AFFINE)
      throw std::logic_error("door opener: every actuator must be a position servo on a joint");
    joint_actuator_[m.actuator_trnid[2 * i]] = i;
  }
  for (int j : arm_joints_)
    if (joint_actuator_[j] < 0) throw std::logic_error("door opener: an arm joint has no servo");
  for (int j = 0; j < m.njnt; ++j) {
    const char* text = mj_id2name(&m, mjOBJ_JOINT, j);
    std::string_view name = text ? text : "";
    bool finger = name.size() == 4 && (name.starts_with("FF") || name.starts_with("MF") ||
                                       name.starts_with("RF") || name.starts_with("LF"));
    if (finger && name.ends_with("J2")) flex_joints_.push_back(j);
    if (finger && name.ends_with("J1")) curl_joints_.push_back(j);
    if (finger && name.ends_with("J0")) distal_joints_.push_back(j);
  }
  // The palm's orientation relative to the latch at the reference pose: the
  // grip keeps it while the handle turns.
  mjData* d = mj_makeData(&m);
  mj_kinematics(&m, d);
  double latch_t[9];
  mju_transpose(latch_t, d->xmat + 9 * latch_body_, 3, 3);
  mju_mulMatMat(hand_in_latch_.data(), latch_t, d->site_xmat + 9 * grasp_site_, 3, 3, 3);
  mj_deleteData(d);
}

void DoorOpener::restart() {
  integral_.fill(0.0);
  phase_ = Phase::Reach;
  phase_steps_ = 0;
}

std::vector<double> DoorOpener::act(const mjModel& m, const mjData& d) {
  advance(d);
  Goal g = goal(d);
  std::vector<double> q(m.nq, 0.0);
  arm_targets(m, d, g, q);
  finger_targets(m, g, q);
  std::vector<double> action(m.nu);
  for (int i = 0; i < m.nu; ++i)
    action[i] = servo_action(m, i, q[m.jnt_qposadr[m.actuator_trnid[2 * i]]]);
  return action;
}

void DoorOpener::advance(const mjData& d) {
  double error = goal_error(d), latch = d.qpos[latch_qpos_], hinge = d.qpos[hinge_qpos_];
  bool stalled = phase_steps_ >= kStallSteps && d.qvel[hinge_dof_] < kStallSpeed && hinge < kSwingGoal;
  bool there = error < kWaypointReached || phase_steps_ >= kWaypointSteps;
  double rel[3], palm[3];  // the palm in the door's frame
  mju_sub3(rel, d.site_xpos + 3 * grasp_site_, d.xpos + 3 * door_body_);
  mju_mulMatTVec(palm, d.xmat + 9 * door_body_, rel, 3, 3);
  bool beyond_edge = palm[0] < kBeyondEdge[0] + kWaypointReached;
  bool behind = palm[1] > kBehindEdge[1] - kWaypointReached;
  Phase next = phase_;
  switch (phase_) {
    case Phase::Reach: if (error < kAboveReached) next = Phase::Descend; break;
    case Phase::Descend:
      if (error < kGraspReached || latch > kPressed || phase_steps_ >= kDescendSteps) next = Phase::Close;
      break;
    case Phase::Close: if (phase_steps_ >= kCloseSteps) next = Phase::Turn; break;
    case Phase::Turn: if (latch >= kTurned) next = Phase::Pull; break;
    case Phase::Pull: if (hinge >= kLetGo) next = Phase::Release; break;
    case Phase::Release: if (stalled) next = Phase::Retreat; break;
    case Phase::Retreat: if (there || beyond_edge) next = Phase::Around; break;
    case Phase::Around: if (there || behind) next = Phase::Behind; break;
    case Phase::Behind: if (there) next = Phase::Push; break;
    case Phase::Push: if (stalled && phase_steps_ >= kWaypointSteps) next = Phase::Retreat; break;
  }
  phase_steps_ = next == phase_ ? phase_steps_ + 1 : 0;
  phase_ = next;
}

DoorOpener::Goal DoorOpener::goal(const mjData& d) const {
  if (phase_ >= Phase::Retreat) return push_goal(d);
  Goal g;
  double local[3] = {kGrasp[0], kGrasp[1], kGrasp[2]};
  double latch = d.qpos[latch_qpos_], hinge = d.qpos[hinge_qpos_], turn = 0.0, swing = 0.0;
  bool gripping = phase_ == Phase::Close || phase_ == Phase::Turn || phase_ == Phase::Pull;
  g.fingers_flex = gripping ? kGripFlex : phase_ == Phase::Release ? 0.0 : kHookFlex;
  g.fingers_curl = gripping ? kGripCurl : phase_ == Phase::Release ? 0.0 : kHookCurl;
  g.rotation_weight = phase_ == Phase::Pull ? kPullWeight : phase_ == Phase::Release ? 0.0 : kTurnWeight;
  g.speed = phase_ == Phase::Pull ? kPullSpeed : phase_ == Phase::Release ? kReleaseSpeed : kReachSpeed;
  if (phase_ == Phase::Release) {
    g.thumb_rotation = kThumbAway[0];
    g.thumb_flex = kThumbAway[1];
  }
  if (phase_ == Phase::Reach) local[2] += kAbove;
  if (phase_ == Phase::Turn || phase_ == Phase::Pull) turn = std::min(kTurnGoal - latch, kTurnLead);
  if (phase_ == Phase::Pull) swing = std::min(kSwingGoal - hinge, kLead);
  if (phase_ == Phase::Release) swing = kLead;
  latch_pose(d, local, turn, swing, g.position.data(), g.rotation.data());
  if (phase_ == Phase::Pull) {
    // the hand keeps its roll on the handle, not the door's yaw (which the arm cannot follow)
    double unused[3];
    latch_pose(d, local, turn, 0.0, unused, g.rotation.data());
  }
  if (phase_ == Phase::Release) {
    // along with the door and away from its hinge axis, out of its way
    double out[3];
    mju_sub3(out, d.site_xpos + 3 * grasp_site_, d.xanchor + 3 * hinge_joint_);
    out[2] = 0.0;
    mju_normalize3(out);
    mju_addToScl3(g.position.data(), out, kStepAside);
  }
  return g;
}

// When the door stops short: the open hand goes round the door's free edge
// (a point beyond it in front, one beyond it behind, one behind the door)
// and pushes the door's back towards its swing.
DoorOpener::Goal DoorOpener::push_goal(const mjData& d) const {
  Goal g;
  g.speed = kReachSpeed;
  g.thumb_rotation = kThumbAway[0];
  g.thumb_flex = kThumbAway[1];
  const double* waypoint = phase_ == Phase::Retreat  ? kBeyondEdge
                           : phase_ == Phase::Around ? kBehindEdge
                           : phase_ == Phase::Behind ? kBehindDoor
                                                     : kPushPoint;
  double local[3] = {waypoint[0], waypoint[1], waypoint[2]}, rel[3];
  double swing = phase_ == Phase::Push ? kLead : 0.0;
  double rot[9];
  mju_rotVecMat(g.position.data(), local, d.xmat + 9 * door_body_);
  mju_addTo3(g.position.data(), d.xpos + 3 * door_body_);
  rotation_about(d.xaxis + 3 * hinge_joint_, swing, rot);
  mju_sub3(rel, g.position.data(), d.xanchor + 3 * hinge_joint_);
  mju_rotVecMat(g.position.data(), rel, rot);
  mju_addTo3(g.position.data(), d.xanchor + 3 * hinge_joint_);
  mju_copy(g.rotation.data(), d.site_xmat + 9 * grasp_site_, 9);
  return g;
}

void DoorOpener::latch_pose(const mjData& d, const double local[3], double turn, double swing,
                            double position[3], double rotation[9]) const {
  const double* frame = d.xmat + 9 * latch_body_;
  mju_rotVecMat(position, local, frame);
  mju_addTo3(position, d.xpos + 3 * latch_body_);
  double by_latch[9], by_hinge[9], hand[9], turned[9];
  rotation_about(d.xaxis + 3 * latch_joint_, turn, by_latch);
  rotation_about(d.xaxis + 3 * hinge_joint_, swing, by_hinge);
  rotate_point(by_latch, d.xanchor + 3 * latch_joint_, position);
  rotate_point(by_hinge, d.xanchor + 3 * hinge_joint_, position);
  mju_mulMatMat(hand, frame, hand_in_latch_.data(), 3, 3, 3);
  mju_mulMatMat(turned, by_latch, hand, 3, 3, 3);
  mju_mulMatMat(rotation, by_hinge, turned, 3, 3, 3);
}

double DoorOpener::goal_error(const mjData& d) const {
  Goal g = goal(d);
  double e[3];
  mju_sub3(e, g.position.data(), d.site_xpos + 3 * grasp_site_);
  return mju_norm3(e);
}

// Damped least squares: the arm joint increments that move the palm site
// towards the goal (position, and orientation with its weight), and the joint
// velocities that approach it at a bounded speed.
DoorOpener::ArmStep DoorOpener::arm_step(const mjModel& m, const mjData& d, const Goal& g) const {
  std::vector<double> jp(3 * m.nv), jr(3 * m.nv);
  mj_jacSite(&m, &d, jp.data(), jr.data(), grasp_site_);
  double jac[36], e[6], v[6], w = g.rotation_weight;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 6; ++c) {
      int dof = m.jnt_dofadr[arm_joints_[c]];
      jac[6 * r + c] = jp[m.nv * r + dof];
      jac[6 * (r + 3) + c] = w * jr[m.nv * r + dof];
    }
  mju_sub3(e, g.position.data(), d.site_xpos + 3 * grasp_site_);
  orientation_error(d.site_xmat + 9 * grasp_site_, g.rotation.data(), e + 3);
  mju_scl3(e + 3, e + 3, w);
  double norm = mju_norm3(e);
  mju_scl(v, e, std::min(1.0 / kApproachTime, g.speed / std::max(norm, 1e-9)), 6);
  if (norm > kMaxCorrection) mju_scl3(e, e, kMaxCorrection / norm);
  double a[36], y[6];
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      a[6 * i + j] = i == j ? 1e-3 : 0.0;
      for (int k = 0; k < 6; ++k) a[6 * i + j] += jac[6 * i + k] * jac[6 * j + k];
    }
  mju_cholFactor(a, 6, 1e-10);
  ArmStep step;
  mju_cholSolve(y, a, e, 6);
  for (int c = 0; c < 6; ++c)
    for (int r = 0; r < 6; ++r) step.dq[c] += jac[6 * r + c] * y[r];
  mju_cholSolve(y, a, v, 6);
  for (int c = 0; c < 6; ++c)
    for (int r = 0; r < 6; ++r) step.velocity[c] += jac[6 * r + c] * y[r];
  return step;
}

// Servo targets for the arm: the current angle plus the step towards the goal,
// the accumulated correction, gravity compensation and critically damped
// tracking of the approach velocity.
void DoorOpener::arm_targets(const mjModel& m, const mjData& d, const Goal& g, std::vector<double>& q) {
  ArmStep s = arm_step(m, d, g);
  for (int k = 0; k < 6; ++k) {
    int j = arm_joints_[k], dof = m.jnt_dofadr[j], i = joint_actuator_[j];
    double kp = -m.actuator_biasprm[mjNBIAS * i + 1];
    double critical = 2.0 * std::sqrt(kp * d.qM[m.dof_Madr[dof]]) / kp;
    double active = std::max(0.0, critical - m.dof_damping[dof] / kp);
    integral_[k] = std::clamp(integral_[k] + kIntegralGain * s.dq[k], -kIntegralLimit, kIntegralLimit);
    q[m.jnt_qposadr[j]] = d.qpos[m.jnt_qposadr[j]] + s.dq[k] + integral_[k] + critical * s.velocity[k] -
                          active * d.qvel[dof] + d.qfrc_bias[dof] / kp;
  }
}

void DoorOpener::finger_targets(const mjModel& m, const Goal& g, std::vector<double>& q) const {
  for (int j : flex_joints_) q[m.jnt_qposadr[j]] = g.fingers_flex;
  for (int j : curl_joints_) q[m.jnt_qposadr[j]] = g.fingers_curl;
  q[m.jnt_qposadr[thumb_joints_[0]]] = g.thumb_rotation;
  q[m.jnt_qposadr[thumb_joints_[1]]] = g.thumb_flex;
  for (int j : distal_joints_)
    q[m.jnt_qposadr[j]] = std::min(kDistalRatio * g.fingers_curl, m.jnt_range[2 * j + 1]);
}

Policy make_door_opener(const DoorEnv& env) {
  auto opener = std::make_shared<DoorOpener>(env.model());
  const DoorEnv* sim = &env;
  return [opener, sim](std::span<const double>) {
    if (sim->episode_step() == 0) opener->restart();
    return opener->act(sim->model(), sim->data());
  };
}

}  // namespace rv::envs
