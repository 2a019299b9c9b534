// Where a MuJoCo task's variables come from (mujoco.variables in task.toml):
// each variable is one source, or a list of sources whose values are
// concatenated, and its values must add up to the width the schema declares.
// A source is `KIND`, `KIND:NAME,NAME,...` or either with a slice `[lo:hi]`
// of its values:
//   qpos, qvel            joints' positions / velocities (free 7/6, ball 4/3, else 1); no names: all
//   body_pos, body_quat   bodies' frames (xpos 3; xquat 4, w first)
//   body_linvel, body_angvel  bodies' world-frame velocities (3 each)
//   site_pos              sites' positions (3)
//   sensor                sensors' readings (their dimension); no names: all
//   actuator_force, ctrl  actuators' forces / controls (1 each); no names: all
//   cinert, cvel, cfrc_ext, qfrc_actuator  MuJoCo's arrays (10, 6, 6 per body; nv); names: those bodies' rows
//   contact:A,B           1 while a geom of A touches a geom of B (A, B: geoms or bodies), else 0
//   time                  simulated seconds
//   action                the action applied this step (after clipping)
//   mass_centre           the mass-weighted centre of the bodies (3)
//   mass_centre_velocity  its displacement over the step / the step's seconds (3), as Gymnasium's
//                         locomotion tasks measure forward velocity
// All values are read after the step's physics, as MuJoCo leaves them.
#pragma once

#include <mujoco/mujoco.h>

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "envs/core/task_spec.h"

namespace rv::envs::mj {

// Fills the variable array from mjData after each step.
class VariableFiller {
 public:
  struct Problem {
    std::string variable, message;
    bool size = false;  // the sources' width differs from the schema's (else a name or a kind is wrong)
  };
  // Resolves every variable of `spec`'s schema against `model`; what does
  // not resolve is in `problems` (then the filler must not be used).
  VariableFiller(const mjModel& model, const TaskSpec& spec, std::vector<Problem>& problems);

  bool reads_cfrc_ext() const { return cfrc_ext_; }
  bool reads_mass_centre() const { return mass_centre_; }
  // `mass_centre_velocity` is this step's (3 values).
  void fill(const mjModel& m, const mjData& d, std::span<const double> action, const double mass_centre_velocity[3],
            std::span<double> variables) const;

  enum class Field : uint8_t {
    Qpos, Qvel, Xpos, Xquat, SiteXpos, Sensor, ActuatorForce, Ctrl, Cinert, Cvel, CfrcExt, QfrcActuator,
    BodyLinvel, BodyAngvel, Contact, Time, Action, MassCentre, MassCentreVelocity
  };
  struct Value {
    Field field;
    int index;  // into the field's array (for velocities: body * 3 + k; contact: the pair)
  };

 private:
  std::vector<Value> values_;  // one per variable slot
  std::vector<std::pair<std::vector<int>, std::vector<int>>> contacts_;  // geom ids of A and B
  bool cfrc_ext_ = false, mass_centre_ = false;
};

// The mass-weighted centre of the bodies' centres of mass (xipos).
void mass_centre(const mjModel& m, const mjData& d, double out[3]);

}  // namespace rv::envs::mj
