// A scripted opener for the door task: the door's "scripted" baseline policy
// (revolvec rollout --policy scripted), proof that the model can be opened
// within the episode's 400 steps, and a source of successful episodes for
// tests and videos. No trained policy had opened this door, so without it a
// failure to learn could not be told apart from a door that cannot open.
//
// DoorOpener is a small state machine on the simulator's state (palm, latch
// frame, latch and hinge angles): reach above the handle with the fingers
// hooked, lower the palm onto it, close the fingers, roll the hand with the
// handle until the latch frees the bolt, pull the door along its swing, then
// let go and step aside while the door swings on past the goal (the arm
// cannot reach where the handle ends up, so the door is flung). Should the
// door stall, the open hand goes round its free edge and pushes it from
// behind. The arm follows each phase's goal for the palm site by damped
// least squares; what it sends are the joint angles that make the position
// servos pull the palm there. It works on mjModel/mjData alone, so that a
// standalone MuJoCo program can run it too.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

#include "envs/core/task_code.h"

namespace rv::envs {

class DoorEnv;

class DoorOpener {
 public:
  enum class Phase { Reach, Descend, Close, Turn, Pull, Release, Retreat, Around, Behind, Push };

  // Looks up the door model's joints, sites and bodies by name; throws
  // std::logic_error when one is missing.
  explicit DoorOpener(const mjModel& m);
  // Forgets the episode in progress (call after each reset).
  void restart();
  // The 28 actions in [-1, 1] for the current state.
  std::vector<double> act(const mjModel& m, const mjData& d);
  Phase phase() const { return phase_; }

 private:
  struct Goal {
    std::array<double, 3> position{};  // the palm site's target, world frame
    std::array<double, 9> rotation{};  // its target orientation
    double rotation_weight = 0.0;      // 0: orientation free
    double speed = 0.0;                // m/s the palm may approach it at
    double fingers_flex = 0.0;         // proximal joint angle of the four fingers
    double fingers_curl = 0.0;         // middle (and distal) joint angle
    double thumb_rotation = 0.0;       // THJ4
    double thumb_flex = 0.0;           // THJ3
  };

  struct ArmStep {
    std::array<double, 6> dq{};        // rad (m): towards the goal
    std::array<double, 6> velocity{};  // rad/s (m/s): the approach
  };

  void advance(const mjData& d);
  Goal goal(const mjData& d) const;
  Goal push_goal(const mjData& d) const;
  void latch_pose(const mjData& d, const double local[3], double turn, double swing, double position[3],
                  double rotation[9]) const;
  ArmStep arm_step(const mjModel& m, const mjData& d, const Goal& g) const;
  void arm_targets(const mjModel& m, const mjData& d, const Goal& g, std::vector<double>& q);
  void finger_targets(const mjModel& m, const Goal& g, std::vector<double>& q) const;
  double goal_error(const mjData& d) const;

  int grasp_site_, latch_body_, hinge_joint_, latch_joint_, door_body_, hinge_qpos_, latch_qpos_, hinge_dof_;
  std::array<int, 6> arm_joints_{};        // ARTz, ARRx, ARRy, ARRz, WRJ1, WRJ0
  std::array<int, 2> thumb_joints_{};      // THJ4, THJ3
  std::vector<int> joint_actuator_;        // the servo of each joint, or -1
  std::vector<int> flex_joints_, curl_joints_, distal_joints_;  // J2, J1, J0 of FF, MF, RF, LF
  std::array<double, 9> hand_in_latch_{};  // the palm site's orientation in the latch frame at rest
  std::array<double, 6> integral_{};       // accumulated arm correction (holds loads, presses)
  Phase phase_ = Phase::Reach;
  int phase_steps_ = 0;
};

// The opener bound to `env` (it reads env's simulator each step and restarts
// on each new episode). Deterministic: the same episode gives the same actions.
Policy make_door_opener(const DoorEnv& env);

}  // namespace rv::envs
