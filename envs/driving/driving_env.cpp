#include "envs/driving/driving_env.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rv::envs::driving {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 0.1;          // seconds per action
constexpr int kSubsteps = 5;
constexpr double kMaxSteerDeg = 40;  // steer 1.0 would be 40 degrees; commands stop at 0.8
constexpr double kRayOrigin = kCarLength / 2;  // rays start at the front bumper
// With the throttle closed the car slows by 0.9 m/s^2 more than the rolling
// and air resistance alone (about 1.3 m/s^2 in all at 10 m/s): there is no
// brake action, and without engine braking no car ahead could be avoided.
constexpr double kEngineBraking = 0.9;

const VariableDecl kVariables[] = {
    {"curr_x", 1}, {"curr_y", 1}, {"vx", 1}, {"vy", 1}, {"yaw", 1}, {"pitch", 1},
    {"speed", 1}, {"collision", 1}, {"min_pos", 1}, {"angular_velocity_x", 1},
    {"angular_velocity_y", 1}, {"angular_velocity_z", 1}, {"action_list", 4},
    {"total_step_counter", 1}, {"episode_step_counter", 1}, {"distance", 1}};
constexpr std::size_t kSlots = 19;
enum Slot : std::size_t { kSpeed = 6, kMinPos = 8, kActionList = 12, kDistance = 18 };

double wrap_pi(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

DrivingConfig driving_config(const TaskSpec& spec) {
  static const RoadMap grid = RoadMap::street_grid(), loop = RoadMap::single_loop();
  const nlohmann::json& p = spec.simulator.parameters;
  DrivingConfig c;
  std::string map = p.value("map", std::string("street_grid"));
  if (map != "street_grid" && map != "single_loop") {
    throw std::invalid_argument(fmt::format("{}: simulator.parameters.map must be street_grid or single_loop, got `{}`",
                                            spec.task.name, map));
  }
  c.map = map == "street_grid" ? &grid : &loop;
  c.parked_cars = p.value("parked_cars", 0);
  c.moving_cars = p.value("moving_cars", 0);
  c.max_steps = spec.episode.max_steps;
  for (const auto& [key, value] : p.items()) {
    if (key != "map" && key != "parked_cars" && key != "moving_cars") {
      throw std::invalid_argument(fmt::format("{}: unknown simulator.parameters.{} (map, parked_cars, moving_cars)",
                                              spec.task.name, key));
    }
  }
  return c;
}

double action_steer(int index) { return -0.8 + 0.05 * (index % 33); }
double action_throttle(int index) { return index / 33; }

double expert_driving_reward(double speed, double min_pos, double distance,
                             std::span<const double, 4> action_list) {
  const double delta = 0.2, beta = 0.25, v_min = 9.0, v_max = 10.5, dis_safe = 6.0, gamma = 0.5;
  const double c_pos = 0.44, c_sm = 0.76, c_speed = 0.98, c_sensor = 0.48;
  double r_pos = std::exp(-delta * (min_pos * min_pos - beta));
  double r_speed = speed < v_min   ? -std::fabs(speed - v_min) / v_min
                   : speed > v_max ? -std::fabs(speed - v_max) / speed
                                   : 1.0;
  double r_sensor = distance < dis_safe ? -(dis_safe - distance) / dis_safe : 0.5;
  double mean = 0.0, var = 0.0;
  for (double a : action_list) mean += a / 4.0;
  for (double a : action_list) var += (a - mean) * (a - mean) / 4.0;
  double r_sm = -gamma * std::sqrt(var);
  return c_pos * r_pos + c_sm * r_sm + c_speed * r_speed + c_sensor * r_sensor;
}

DrivingEnv::DrivingEnv(std::shared_ptr<const TaskSpec> spec)
    : Env(spec, Space::discrete(kActions), kObservationSize, kSlots),
      config_(driving_config(*spec)),
      traffic_(*config_.map) {
  check_schema(kVariables);
  nearby_.reserve(64);
}

Box DrivingEnv::ego_box() const {
  Box b;
  b.centre = pos_;
  b.axis = direction(heading_);
  b.half_length = kCarLength / 2;
  b.half_width = kCarWidth / 2;
  return b;
}

void DrivingEnv::do_reset(uint64_t seed) {
  rng_ = Rng(seed);
  const RoadMap& map = *config_.map;
  const Pose& line = map.start_lines()[rng_.below(map.start_lines().size())];
  Vec2 along = direction(line.heading), left{-along.y, along.x};
  pos_ = line.pos + along * rng_.uniform(0.0, 10.0) + left * rng_.uniform(-0.5, 0.5);
  heading_ = wrap_pi(line.heading + rng_.uniform(-3.0, 3.0) * kPi / 180);
  speed_ = rng_.uniform(6.0, 8.0);
  steer_ = throttle_ = yaw_rate_ = beta_ = 0.0;
  action_list_.fill(0.0);
  collision_ = false;
  slow_steps_ = 0;
  traffic_.reset(rng_, config_.parked_cars, config_.moving_cars, pos_, 25.0);
  road_ = map.query(pos_);
  cast_rays();
  fill_variables();
  fill_observation();
  scene_.clear();
  for (const Box& b : traffic_.parked()) {
    scene_.insert(scene_.end(), {b.centre.x, b.centre.y, std::atan2(b.axis.y, b.axis.x)});
  }
  fill_render_state();
}

void DrivingEnv::integrate(double steer, double throttle) {
  double delta = steer * kMaxSteerDeg * kPi / 180;
  beta_ = std::atan(0.5 * std::tan(delta));
  double h = kDt / kSubsteps;
  double turn = std::sin(beta_) / (kCarLength / 2);
  for (int i = 0; i < kSubsteps; ++i) {
    double course = heading_ + beta_;
    pos_.x += speed_ * std::cos(course) * h;
    pos_.y += speed_ * std::sin(course) * h;
    heading_ += speed_ * turn * h;
    double a = throttle * 4.0 * (1.0 - speed_ / 25.0) - 0.3 - 0.0012 * speed_ * speed_ -
               (1.0 - throttle) * kEngineBraking;
    speed_ = std::max(0.0, speed_ + a * h);
  }
  heading_ = wrap_pi(heading_);
  yaw_rate_ = speed_ * turn;
}

StepResult DrivingEnv::do_step(std::span<const double> action) {
  int index = static_cast<int>(action[0]);
  steer_ = action_steer(index);
  throttle_ = action_throttle(index);
  integrate(steer_, throttle_);
  Box ego = ego_box();
  traffic_.step(kDt, ego, speed_);
  if (episode_step() == 1) action_list_.fill(steer_);
  else {
    std::rotate(action_list_.begin(), action_list_.begin() + 1, action_list_.end());
    action_list_[3] = steer_;
  }
  road_ = config_.map->query(pos_, road_.piece);
  cast_rays();
  collision_ = detect_collision(road_);
  slow_steps_ = speed_ < 2.0 ? slow_steps_ + 1 : 0;
  fill_variables();
  fill_observation();
  fill_render_state();
  reward_ = expert_reward();
  StepResult r;
  r.terminated = collision_ || slow_steps_ > 10;
  r.truncated = !r.terminated && episode_step() >= config_.max_steps;
  return r;
}

bool DrivingEnv::detect_collision(const RoadQuery& q) const {
  if (q.offset > config_.map->half_width()) return true;
  Box ego = ego_box();
  return std::any_of(nearby_.begin(), nearby_.end(), [&](const Box* b) { return overlap(ego, *b); });
}

void DrivingEnv::cast_rays() {
  nearby_.clear();
  const double reach = kRayRange + kRayOrigin + 3.0;
  auto consider = [&](const Box& b) {
    if ((b.centre - pos_).norm2() < reach * reach) nearby_.push_back(&b);
  };
  for (const Box& b : traffic_.parked()) consider(b);
  for (const MovingCar& c : traffic_.moving()) consider(c.box);
  Vec2 h = direction(heading_);
  Vec2 origin = pos_ + h * kRayOrigin;
  for (int k = 0; k < kRays; ++k) {
    double range = kRayRange;
    Vec2 dir = direction(heading_ + (-80.0 + 20.0 * k) * kPi / 180);
    for (const Box* b : nearby_) range = std::min(range, ray_hit(origin, dir, *b));
    rays_[k] = range;
  }
}

double DrivingEnv::expert_reward() const {
  std::span<const double, 4> list(variables_.data() + kActionList, 4);
  return expert_driving_reward(variables_[kSpeed], variables_[kMinPos], variables_[kDistance], list);
}

void DrivingEnv::fill_variables() {
  double* v = variables_.data();
  double course = heading_ + beta_;
  v[0] = pos_.x, v[1] = pos_.y;
  v[2] = speed_ * std::cos(course), v[3] = speed_ * std::sin(course);
  v[4] = heading_ * 180 / kPi, v[5] = 0.0;
  v[kSpeed] = speed_;
  v[7] = collision_ ? 1.0 : 0.0;
  v[kMinPos] = road_.min_pos;
  v[9] = 0.0, v[10] = 0.0, v[11] = yaw_rate_;
  std::copy(action_list_.begin(), action_list_.end(), v + kActionList);
  v[16] = static_cast<double>(total_steps());
  v[17] = episode_step();
  v[kDistance] = rays_[kRays / 2];
}

void DrivingEnv::fill_observation() {
  double* o = observation_.data();
  Vec2 h = direction(heading_), left{-h.y, h.x};
  double sign = road_.tangent.dot(h) >= 0 ? 1.0 : -1.0;
  Vec2 t = road_.tangent * sign;
  o[0] = h.y, o[1] = h.x;
  o[2] = variables_[2] / 10, o[3] = variables_[3] / 10, o[4] = speed_ / 10;
  o[5] = steer_ / 0.8;
  o[6] = road_.signed_offset * sign / config_.map->half_width();
  o[7] = std::atan2(t.cross(h), t.dot(h)) / kPi;
  int i = 8;
  for (double d : {5.0, 10.0, 20.0}) {
    Vec2 rel = config_.map->ahead(road_, sign, d) - pos_;
    o[i++] = rel.dot(h) / 20, o[i++] = rel.dot(left) / 20;
  }
  for (int k = 0; k < kRays; ++k) o[i++] = rays_[k] / kRayRange;
  for (double a : action_list_) o[i++] = a / 0.8;
  o[i++] = throttle_;
  if (i != static_cast<int>(kObservationSize)) throw std::logic_error("driving observation size");
}

void DrivingEnv::fill_render_state() {
  state_.assign({pos_.x, pos_.y, heading_, speed_, steer_, throttle_, collision_ ? 1.0 : 0.0});
  for (const MovingCar& c : traffic_.moving()) {
    state_.insert(state_.end(), {c.box.centre.x, c.box.centre.y, std::atan2(c.box.axis.y, c.box.axis.x)});
  }
}

void DrivingEnv::restore_for_render(std::span<const double> scene, std::span<const double> state) {
  if (scene.size() % 3 != 0 || state.size() < 7 || (state.size() - 7) % 3 != 0) {
    throw std::invalid_argument("driving: recorded scene or state has the wrong size");
  }
  auto box_at = [](const double* p) {
    Box b;
    b.centre = {p[0], p[1]};
    b.axis = direction(p[2]);
    b.half_length = kCarLength / 2, b.half_width = kCarWidth / 2;
    return b;
  };
  std::vector<Box> parked, moving;
  for (std::size_t i = 0; i < scene.size(); i += 3) parked.push_back(box_at(&scene[i]));
  for (std::size_t i = 7; i < state.size(); i += 3) moving.push_back(box_at(&state[i]));
  traffic_.set_parked(std::move(parked));
  traffic_.set_moving_boxes(moving);
  pos_ = {state[0], state[1]};
  heading_ = state[2], speed_ = state[3], steer_ = state[4], throttle_ = state[5];
  collision_ = state[6] != 0.0;
  scene_.assign(scene.begin(), scene.end());
  state_.assign(state.begin(), state.end());
  road_ = config_.map->query(pos_);
  cast_rays();
}

}  // namespace rv::envs::driving
