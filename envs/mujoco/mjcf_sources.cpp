#include "envs/mujoco/mjcf_sources.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <regex>
#include <string_view>

namespace rv::envs::mj {

namespace {

using Field = VariableFiller::Field;
using Value = VariableFiller::Value;

struct Source {
  std::string kind;
  std::vector<std::string> names;
  std::optional<int> lo, hi;
};

std::optional<Source> parse(const std::string& text, std::string& error) {
  static const std::regex form(R"(\s*([a-z_]+)\s*(?::\s*([^\[\]]*?))?\s*(?:\[\s*(-?\d*)\s*:\s*(-?\d*)\s*\])?\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) {
    error = fmt::format("`{}` is not a source: write KIND, KIND:NAME,... or either with [lo:hi]", text);
    return std::nullopt;
  }
  Source s;
  s.kind = m[1].str();
  std::string names = m[2].str();
  for (std::size_t at = 0; !names.empty() && at <= names.size();) {
    std::size_t comma = names.find(',', at);
    std::string n = names.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    n.erase(0, n.find_first_not_of(' '));
    n.erase(n.find_last_not_of(' ') + 1);
    if (!n.empty()) s.names.push_back(n);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (m[3].matched && !m[3].str().empty()) s.lo = std::stoi(m[3].str());
  if (m[4].matched && !m[4].str().empty()) s.hi = std::stoi(m[4].str());
  return s;
}

// "the model has no body `hand` (its bodies: world, torso, ...)".
std::string no_such(const mjModel& m, mjtObj type, int count, const std::string& name, const char* what) {
  std::string known;
  int listed = 0;
  for (int i = 0; i < count && listed < 12; ++i) {
    const char* n = mj_id2name(&m, type, i);
    if (n && *n) known += (listed++ ? ", " : "") + std::string(n);
  }
  if (listed < count && !known.empty()) known += ", ...";
  std::string plural = std::string_view(what) == "body" ? "bodies" : std::string(what) + "s";
  return fmt::format("the model has no {} `{}` ({})", what, name,
                     known.empty() ? "it names none" : fmt::format("its {}: {}", plural, known));
}

int object_count(const mjModel& m, mjtObj type) {
  switch (type) {
    case mjOBJ_JOINT: return m.njnt;
    case mjOBJ_BODY: return m.nbody;
    case mjOBJ_SITE: return m.nsite;
    case mjOBJ_SENSOR: return m.nsensor;
    case mjOBJ_ACTUATOR: return m.nu;
    case mjOBJ_GEOM: return m.ngeom;
    default: return 0;
  }
}

int id_of(const mjModel& m, mjtObj type, const std::string& name, const char* what, std::string& error) {
  int id = mj_name2id(&m, type, name.c_str());
  if (id < 0 && error.empty()) error = no_such(m, type, object_count(m, type), name, what);
  return id;
}

void push(std::vector<Value>& out, Field f, int from, int count) {
  for (int k = 0; k < count; ++k) out.push_back({f, from + k});
}

void joints(const mjModel& m, const Source& s, bool velocity, std::vector<Value>& out, std::string& error) {
  Field f = velocity ? Field::Qvel : Field::Qpos;
  if (s.names.empty()) return push(out, f, 0, velocity ? m.nv : m.nq);
  for (const std::string& n : s.names) {
    int j = id_of(m, mjOBJ_JOINT, n, "joint", error);
    if (j < 0) return;
    int type = m.jnt_type[j];
    int size = type == mjJNT_FREE ? (velocity ? 6 : 7) : type == mjJNT_BALL ? (velocity ? 3 : 4) : 1;
    push(out, f, velocity ? m.jnt_dofadr[j] : m.jnt_qposadr[j], size);
  }
}

// Sources over a named kind of object, `width` values each at `width * id`.
void per_object(const mjModel& m, const Source& s, mjtObj type, const char* what, Field f, int width,
                std::vector<Value>& out, std::string& error) {
  if (s.names.empty()) {
    error = fmt::format("`{}` needs the names of the {}s: {}:NAME,...", s.kind, what, s.kind);
    return;
  }
  for (const std::string& n : s.names) {
    int id = id_of(m, type, n, what, error);
    if (id >= 0) push(out, f, width * id, width);
  }
}

// MuJoCo's per-body arrays (or nv-sized ones): all, or named bodies' rows.
void arrays(const mjModel& m, const Source& s, Field f, int width, int total, std::vector<Value>& out,
            std::string& error) {
  if (s.names.empty()) return push(out, f, 0, total);
  if (f == Field::QfrcActuator) {
    error = "qfrc_actuator takes no names (it has one value per degree of freedom)";
    return;
  }
  per_object(m, s, mjOBJ_BODY, "body", f, width, out, error);
}

void indexed(const mjModel& m, const Source& s, Field f, std::vector<Value>& out, std::string& error) {
  if (f == Field::Sensor) {
    if (s.names.empty()) return push(out, f, 0, m.nsensordata);
    for (const std::string& n : s.names) {
      int id = id_of(m, mjOBJ_SENSOR, n, "sensor", error);
      if (id >= 0) push(out, f, m.sensor_adr[id], m.sensor_dim[id]);
    }
    return;
  }
  if (s.names.empty()) return push(out, f, 0, m.nu);
  for (const std::string& n : s.names) {
    int id = id_of(m, mjOBJ_ACTUATOR, n, "actuator", error);
    if (id >= 0) out.push_back({f, id});
  }
}

// The geoms of a name: that geom, or every geom of that body.
std::vector<int> geoms_of(const mjModel& m, const std::string& name, std::string& error) {
  int g = mj_name2id(&m, mjOBJ_GEOM, name.c_str());
  if (g >= 0) return {g};
  int b = mj_name2id(&m, mjOBJ_BODY, name.c_str());
  std::vector<int> out;
  for (int k = 0; b >= 0 && k < m.ngeom; ++k) {
    if (m.geom_bodyid[k] == b) out.push_back(k);
  }
  if (b < 0 && error.empty()) error = no_such(m, mjOBJ_GEOM, m.ngeom, name, "geom") + " and no body of that name";
  return out;
}

// The values of one source, before its slice.
std::vector<Value> resolve(const mjModel& m, const Source& s, int action_size,
                           std::vector<std::pair<std::vector<int>, std::vector<int>>>& contacts, std::string& error) {
  std::vector<Value> v;
  const std::string& k = s.kind;
  if (k == "qpos" || k == "qvel") joints(m, s, k == "qvel", v, error);
  else if (k == "body_pos") per_object(m, s, mjOBJ_BODY, "body", Field::Xpos, 3, v, error);
  else if (k == "body_quat") per_object(m, s, mjOBJ_BODY, "body", Field::Xquat, 4, v, error);
  else if (k == "body_linvel") per_object(m, s, mjOBJ_BODY, "body", Field::BodyLinvel, 3, v, error);
  else if (k == "body_angvel") per_object(m, s, mjOBJ_BODY, "body", Field::BodyAngvel, 3, v, error);
  else if (k == "site_pos") per_object(m, s, mjOBJ_SITE, "site", Field::SiteXpos, 3, v, error);
  else if (k == "sensor") indexed(m, s, Field::Sensor, v, error);
  else if (k == "actuator_force") indexed(m, s, Field::ActuatorForce, v, error);
  else if (k == "ctrl") indexed(m, s, Field::Ctrl, v, error);
  else if (k == "cinert") arrays(m, s, Field::Cinert, 10, 10 * m.nbody, v, error);
  else if (k == "cvel") arrays(m, s, Field::Cvel, 6, 6 * m.nbody, v, error);
  else if (k == "cfrc_ext") arrays(m, s, Field::CfrcExt, 6, 6 * m.nbody, v, error);
  else if (k == "qfrc_actuator") arrays(m, s, Field::QfrcActuator, 1, m.nv, v, error);
  else if (k == "time") push(v, Field::Time, 0, 1);
  else if (k == "action") push(v, Field::Action, 0, action_size);
  else if (k == "mass_centre") push(v, Field::MassCentre, 0, 3);
  else if (k == "mass_centre_velocity") push(v, Field::MassCentreVelocity, 0, 3);
  else if (k == "contact") {
    if (s.names.size() != 2) {
      error = "contact takes two names: contact:A,B (geoms or bodies)";
    } else {
      contacts.emplace_back(geoms_of(m, s.names[0], error), geoms_of(m, s.names[1], error));
      push(v, Field::Contact, static_cast<int>(contacts.size()) - 1, 1);
    }
  } else {
    error = fmt::format("unknown source kind `{}` (qpos, qvel, body_pos, body_quat, body_linvel, body_angvel, "
                        "site_pos, sensor, actuator_force, ctrl, cinert, cvel, cfrc_ext, qfrc_actuator, contact, "
                        "time, action, mass_centre, mass_centre_velocity)", k);
  }
  return v;
}

std::vector<Value> sliced(std::vector<Value> v, const Source& s, std::string& error) {
  if ((!s.lo && !s.hi) || !error.empty()) return v;
  int n = static_cast<int>(v.size());
  int lo = s.lo.value_or(0), hi = s.hi.value_or(n);
  if (lo < 0) lo += n;
  if (hi < 0) hi += n;
  if (lo < 0 || hi > n || lo > hi) {
    error = fmt::format("the slice [{}:{}] is outside the source's {} values", lo, hi, n);
    return {};
  }
  return {v.begin() + lo, v.begin() + hi};
}

std::vector<std::string> source_texts(const nlohmann::json& entry) {
  std::vector<std::string> out;
  if (entry.is_string()) out.push_back(entry.get<std::string>());
  for (const nlohmann::json& e : entry.is_array() ? entry : nlohmann::json::array()) {
    if (e.is_string()) out.push_back(e.get<std::string>());
  }
  return out;
}

}  // namespace

VariableFiller::VariableFiller(const mjModel& m, const TaskSpec& spec, std::vector<Problem>& problems) {
  const nlohmann::json& map = spec.mujoco.variables;
  int action_size = m.nu;  // one action per actuator (a stated size that differs is RV5007)
  for (const auto& [name, entry] : map.items()) {
    if (!spec.schema->find(name)) problems.push_back({name, "not a variable of schema.toml"});
  }
  for (const SchemaVariable& var : spec.schema->variables) {
    std::vector<std::string> texts = map.contains(var.name) ? source_texts(map[var.name]) : std::vector<std::string>{};
    if (texts.empty()) {
      problems.push_back({var.name, map.contains(var.name) ? "neither a source nor an array of sources"
                                                           : "no source in mujoco.variables"});
      continue;
    }
    std::vector<Value> values;
    std::string error;
    for (const std::string& t : texts) {
      std::optional<Source> s = parse(t, error);
      if (!s) break;
      std::vector<Value> v = sliced(resolve(m, *s, action_size, contacts_, error), *s, error);
      bool contact = s->kind == "contact";
      if (var.type.is_bool() != contact && error.empty()) {
        error = var.type.is_bool() ? "a bool: its source must be a contact" : "a number: a contact source is a bool";
      }
      values.insert(values.end(), v.begin(), v.end());
      cfrc_ext_ = cfrc_ext_ || s->kind == "cfrc_ext";
      mass_centre_ = mass_centre_ || s->kind == "mass_centre" || s->kind == "mass_centre_velocity";
    }
    if (!error.empty()) {
      problems.push_back({var.name, error});
    } else if (values.size() != var.type.width()) {
      problems.push_back({var.name, fmt::format("its sources give {} values, and schema.toml declares it {}",
                                                values.size(), to_string(var.type)), true});
    }
    values_.insert(values_.end(), values.begin(), values.end());
  }
}

void mass_centre(const mjModel& m, const mjData& d, double out[3]) {
  double total = 0.0;
  out[0] = out[1] = out[2] = 0.0;
  for (int b = 0; b < m.nbody; ++b) {
    for (int k = 0; k < 3; ++k) out[k] += m.body_mass[b] * d.xipos[3 * b + k];
    total += m.body_mass[b];
  }
  for (int k = 0; k < 3; ++k) out[k] /= total;
}

void VariableFiller::fill(const mjModel& m, const mjData& d, std::span<const double> action,
                          const double mcv[3], std::span<double> out) const {
  double centre[3] = {0, 0, 0}, velocity[6];
  int velocity_body = -1;  // the body `velocity` holds: its 6 values serve all its slots
  if (mass_centre_) mass_centre(m, d, centre);
  auto contact = [&](int pair) {
    const auto& [a, b] = contacts_[static_cast<std::size_t>(pair)];
    for (int c = 0; c < d.ncon; ++c) {
      int g1 = d.contact[c].geom1, g2 = d.contact[c].geom2;
      auto in = [](const std::vector<int>& s, int g) { return std::find(s.begin(), s.end(), g) != s.end(); };
      if ((in(a, g1) && in(b, g2)) || (in(a, g2) && in(b, g1))) return 1.0;
    }
    return 0.0;
  };
  for (std::size_t k = 0; k < values_.size(); ++k) {
    const Value& v = values_[k];
    switch (v.field) {
      case Field::Qpos: out[k] = d.qpos[v.index]; break;
      case Field::Qvel: out[k] = d.qvel[v.index]; break;
      case Field::Xpos: out[k] = d.xpos[v.index]; break;
      case Field::Xquat: out[k] = d.xquat[v.index]; break;
      case Field::SiteXpos: out[k] = d.site_xpos[v.index]; break;
      case Field::Sensor: out[k] = d.sensordata[v.index]; break;
      case Field::ActuatorForce: out[k] = d.actuator_force[v.index]; break;
      case Field::Ctrl: out[k] = d.ctrl[v.index]; break;
      case Field::Cinert: out[k] = d.cinert[v.index]; break;
      case Field::Cvel: out[k] = d.cvel[v.index]; break;
      case Field::CfrcExt: out[k] = d.cfrc_ext[v.index]; break;
      case Field::QfrcActuator: out[k] = d.qfrc_actuator[v.index]; break;
      case Field::BodyLinvel:
      case Field::BodyAngvel:
        if (v.index / 3 != velocity_body) {
          velocity_body = v.index / 3;
          mj_objectVelocity(&m, &d, mjOBJ_BODY, velocity_body, velocity, 0);
        }
        out[k] = velocity[(v.field == Field::BodyAngvel ? 0 : 3) + v.index % 3];
        break;
      case Field::Contact: out[k] = contact(v.index); break;
      case Field::Time: out[k] = d.time; break;
      case Field::Action: out[k] = action[static_cast<std::size_t>(v.index)]; break;
      case Field::MassCentre: out[k] = centre[v.index]; break;
      case Field::MassCentreVelocity: out[k] = mcv[v.index]; break;
    }
  }
}

}  // namespace rv::envs::mj
