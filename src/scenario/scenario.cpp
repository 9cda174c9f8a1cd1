#include "tractionlab/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "tractionlab/sim/metrics.hpp"

namespace tl {
namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// Walks the YAML tree with the path of every node, so that a message can name
// FILE:LINE:COL, or the --set override a value came from.
class Reader {
 public:
  Reader(std::string file, std::vector<Override> ov) : file_(std::move(file)), ov_(std::move(ov)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& path, const std::string& what) const {
    for (const auto& o : ov_) {
      if (path == o.path || path.rfind(o.path + ".", 0) == 0 || path.rfind(o.path + "[", 0) == 0) {
        throw ScenarioError("--set " + o.path + "=" + o.value + ": " + what);
      }
    }
    YAML::Mark m = n.IsDefined() ? n.Mark() : YAML::Mark::null_mark();
    if (m.is_null()) m = YAML::Mark{};
    throw ScenarioError(file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": " + what);
  }

  // A mapping with only the allowed keys, each once.
  void map(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, path, (path.empty() ? std::string("scenario") : "'" + path + "'") + " must be a mapping (expected key: value lines)");
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, path, "a key must be a plain name");
      const std::string key = it->first.Scalar();
      const std::string kp = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) fail(it->first, kp, "duplicate key '" + key + "'" + where(path) + " (expected each key once)");
      bool ok = false;
      for (const auto& a : allowed) ok = ok || a == key;
      if (!ok) fail(it->first, kp, "unknown key '" + key + "'" + where(path) + " (expected one of: " + join(allowed) + ")");
    }
  }
  static std::string where(const std::string& path) { return path.empty() ? "" : " in '" + path + "'"; }

  YAML::Node required(const YAML::Node& parent, const std::string& path, const std::string& key) const {
    YAML::Node n = parent[key];
    if (!n) fail(parent, path.empty() ? key : path + "." + key, "missing required key '" + key + "'" + where(path));
    return n;
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "'" + path + "' must be a number");
    const std::string& s = n.Scalar();
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) fail(n, path, "'" + path + "' must be a finite number, got '" + s + "'");
    return v;
  }
  double positive(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (!(v > 0.0)) fail(n, path, "'" + path + "' must be > 0, got " + n.Scalar());
    return v;
  }
  double nonneg(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (!(v >= 0.0)) fail(n, path, "'" + path + "' must be >= 0, got " + n.Scalar());
    return v;
  }
  double in_open(const YAML::Node& n, const std::string& path, double lo, double hi) const {
    const double v = number(n, path);
    if (!(v > lo && v < hi)) {
      std::ostringstream os;
      os << "'" << path << "' must lie in (" << lo << ", " << hi << "), got " << n.Scalar();
      fail(n, path, os.str());
    }
    return v;
  }
  std::string string(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "'" + path + "' must be a string");
    return n.Scalar();
  }
  std::string choice(const YAML::Node& n, const std::string& path, const std::vector<std::string>& options) const {
    const std::string s = string(n, path);
    for (const auto& o : options) if (o == s) return s;
    fail(n, path, "unknown " + path + " '" + s + "' (expected one of: " + join(options) + ")");
  }
  bool boolean(const YAML::Node& n, const std::string& path) const {
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      if (s == "true" || s == "on" || s == "yes") return true;
      if (s == "false" || s == "off" || s == "no") return false;
    }
    fail(n, path, "'" + path + "' must be true or false");
  }

  // A number (a constant) or a list of [x, y] pairs with x strictly increasing.
  Schedule schedule(const YAML::Node& n, const std::string& path, Schedule::Kind kind, bool y_positive,
                    bool y_nonneg) const {
    Schedule s;
    s.kind = kind;
    auto check_y = [&](const YAML::Node& yn, const std::string& p) {
      if (y_positive) return positive(yn, p);
      if (y_nonneg) return nonneg(yn, p);
      return number(yn, p);
    };
    if (n.IsScalar()) {
      s.points.push_back({0.0, check_y(n, path)});
      return s;
    }
    if (!n.IsSequence() || n.size() == 0)
      fail(n, path, "'" + path + "' must be a number or a non-empty list of [x, value] pairs");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      const YAML::Node& e = n[i];
      if (!e.IsSequence() || e.size() != 2) fail(e, p, "'" + p + "' must be a pair [x, value]");
      const double x = number(e[0], p);
      const double y = check_y(e[1], p);
      if (!s.points.empty() && !(x > s.points.back().first))
        fail(e, p, "'" + p + "': breakpoints must be strictly increasing (got " + e[0].Scalar() + " after " +
                       std::to_string(s.points.back().first) + ")");
      s.points.push_back({x, y});
    }
    return s;
  }

 private:
  std::string file_;
  std::vector<Override> ov_;
};

void apply_override(YAML::Node& root, const Override& o) {
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set " + o.path + "=" + o.value + ": value is not valid YAML (" + e.msg + ")");
  }
  std::vector<std::string> parts;
  std::stringstream ss(o.path);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ScenarioError("--set " + o.path + "=" + o.value + ": empty key in path (expected key.path=value)");
    parts.push_back(p);
  }
  YAML::Node cur = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (cur[parts[i]] && !cur[parts[i]].IsMap())
      throw ScenarioError("--set " + o.path + "=" + o.value + ": '" + parts[i] + "' is not a mapping");
    if (!cur[parts[i]]) cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[parts[i]];
    cur.reset(next);
  }
  cur[parts.back()] = value;
}

}  // namespace

Override parse_override(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw ScenarioError("--set " + arg + ": expected key.path=value (for example --set road.mu=0.3)");
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

Scenario load_scenario(const std::string& file, const std::vector<Override>& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file + ":1:1: cannot open the file (expected a readable scenario file)");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_scenario_text(ss.str(), file, overrides);
}

Scenario load_scenario_text(const std::string& text, const std::string& file, const std::vector<Override>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                        ": not valid YAML: " + e.msg + " (expected a YAML mapping of scenario keys)");
  }
  if (!root || root.IsNull()) throw ScenarioError(file + ":1:1: empty scenario (expected a YAML mapping with name, vehicle, tire, road, initial, driver, sim)");
  if (!root.IsMap()) {
    Reader r(file, {});
    r.fail(root, "", "the scenario must be a mapping of keys (expected name, vehicle, tire, road, ...)");
  }
  for (const auto& o : overrides) apply_override(root, o);

  Reader r(file, overrides);
  Scenario sc;
  sc.file = file;
  r.map(root, "", {"name", "description", "vehicle", "tire", "road", "initial", "driver", "controller", "sim",
                   "metrics", "render", "expect"});
  sc.name = r.string(r.required(root, "", "name"), "name");
  if (root["description"]) sc.description = r.string(root["description"], "description");

  // vehicle
  {
    const YAML::Node v = r.required(root, "", "vehicle");
    auto& s = sc.vehicle;
    if (v.IsMap() && v["model"]) s.model = r.choice(v["model"], "vehicle.model", {"quarter_car", "car"});
    const bool car = s.model == "car";
    std::vector<std::string> keys = {"model", "mass", "wheel_mass", "wheel_inertia", "wheel_radius", "wheel_width",
                                     "air_drag", "rolling_resistance", "wheel_viscous_friction", "max_brake_torque",
                                     "tire_vertical_stiffness", "tire_vertical_damping"};
    if (car) {
      for (const char* k : {"preset", "cg_to_front", "wheelbase", "track_front", "track_rear", "cg_height", "inertia",
                            "suspension", "brakes", "driveline", "steering_ratio", "max_steer", "body", "wheel_joint"})
        keys.push_back(k);
    }
    r.map(v, "vehicle", keys);
    if (car) {
      // Preset `sedan` (docs/vehicles.md): a representative mid-size saloon.
      r.choice(r.required(v, "vehicle", "preset"), "vehicle.preset", {"sedan"});
      s.mass = 1500.0;
      s.wheel_mass = 20.0;
      s.wheel_inertia = 1.1;
      s.wheel_radius = 0.31;
      s.wheel_width = 0.205;
      s.air_drag = 0.40;
      s.max_brake_torque = 4000.0;
      s.tire_vertical_stiffness = 2.5e5;
      s.rr_paper_form = false;  // the car: the textbook rolling-resistance moment, counted once
      s.car = CarSpec{};
    }
    auto opt_pos = [&](const char* k, double& out) {
      if (v[k]) out = r.positive(v[k], std::string("vehicle.") + k);
      else if (!car && (std::string(k) == "mass" || std::string(k) == "wheel_inertia" || std::string(k) == "wheel_radius"))
        r.fail(v, std::string("vehicle.") + k, std::string("missing required key '") + k + "' in 'vehicle'");
    };
    opt_pos("mass", s.mass);
    opt_pos("wheel_inertia", s.wheel_inertia);
    opt_pos("wheel_radius", s.wheel_radius);
    if (!car) s.wheel_mass = std::min(20.0, 0.1 * s.mass);
    if (v["wheel_mass"]) s.wheel_mass = r.positive(v["wheel_mass"], "vehicle.wheel_mass");
    if (!((car ? 4.0 : 1.0) * s.wheel_mass < s.mass))
      r.fail(v["wheel_mass"] ? v["wheel_mass"] : v, "vehicle.wheel_mass", "'vehicle.wheel_mass' is too large: the mass carried includes the wheels");
    if (v["wheel_width"]) s.wheel_width = r.positive(v["wheel_width"], "vehicle.wheel_width");
    if (v["air_drag"]) s.air_drag = r.nonneg(v["air_drag"], "vehicle.air_drag");
    if (v["rolling_resistance"]) {
      const YAML::Node rr = v["rolling_resistance"];
      r.map(rr, "vehicle.rolling_resistance", {"c1", "c2", "form"});
      if (rr["c1"]) s.c1 = r.nonneg(rr["c1"], "vehicle.rolling_resistance.c1");
      if (rr["c2"]) s.c2 = r.nonneg(rr["c2"], "vehicle.rolling_resistance.c2");
      if (rr["form"]) s.rr_paper_form = r.choice(rr["form"], "vehicle.rolling_resistance.form", {"paper", "moment"}) == "paper";
    }
    if (v["wheel_viscous_friction"]) s.wheel_viscous_friction = r.nonneg(v["wheel_viscous_friction"], "vehicle.wheel_viscous_friction");
    if (v["max_brake_torque"]) s.max_brake_torque = r.positive(v["max_brake_torque"], "vehicle.max_brake_torque");
    if (v["tire_vertical_stiffness"]) s.tire_vertical_stiffness = r.positive(v["tire_vertical_stiffness"], "vehicle.tire_vertical_stiffness");
    if (v["tire_vertical_damping"]) s.tire_vertical_damping = r.nonneg(v["tire_vertical_damping"], "vehicle.tire_vertical_damping");
    if (car) {
      CarSpec& c = s.car;
      auto pos = [&](const YAML::Node& n, const std::string& path, double& out) {
        if (n) out = r.positive(n, path);
      };
      auto nonneg = [&](const YAML::Node& n, const std::string& path, double& out) {
        if (n) out = r.nonneg(n, path);
      };
      pos(v["wheelbase"], "vehicle.wheelbase", c.wheelbase);
      pos(v["cg_to_front"], "vehicle.cg_to_front", c.cg_to_front);
      if (!(c.cg_to_front < c.wheelbase)) r.fail(v["cg_to_front"] ? v["cg_to_front"] : v, "vehicle.cg_to_front", "'vehicle.cg_to_front' must lie between the axles (< wheelbase)");
      pos(v["track_front"], "vehicle.track_front", c.track_front);
      pos(v["track_rear"], "vehicle.track_rear", c.track_rear);
      pos(v["cg_height"], "vehicle.cg_height", c.cg_height);
      pos(v["steering_ratio"], "vehicle.steering_ratio", c.steering_ratio);
      if (v["wheel_joint"]) c.wheel_joint = r.choice(v["wheel_joint"], "vehicle.wheel_joint", {"lean", "generic6dof"});
      pos(v["max_steer"], "vehicle.max_steer", c.max_steer);
      if (v["inertia"]) {
        const YAML::Node n = v["inertia"];
        r.map(n, "vehicle.inertia", {"xx", "yy", "zz"});
        pos(n["xx"], "vehicle.inertia.xx", c.inertia_xx);
        pos(n["yy"], "vehicle.inertia.yy", c.inertia_yy);
        pos(n["zz"], "vehicle.inertia.zz", c.inertia_zz);
      }
      if (v["body"]) {
        const YAML::Node n = v["body"];
        r.map(n, "vehicle.body", {"length", "width", "height"});
        pos(n["length"], "vehicle.body.length", c.body_length);
        pos(n["width"], "vehicle.body.width", c.body_width);
        pos(n["height"], "vehicle.body.height", c.body_height);
      }
      if (v["suspension"]) {
        const YAML::Node n = v["suspension"];
        r.map(n, "vehicle.suspension", {"front", "rear"});
        for (const char* axle : {"front", "rear"}) {
          if (!n[axle]) continue;
          const std::string P = std::string("vehicle.suspension.") + axle;
          SuspensionSpec& sp = std::string(axle) == "front" ? c.front : c.rear;
          const YAML::Node a = n[axle];
          r.map(a, P, {"stiffness", "damping", "travel_bump", "travel_rebound", "anti_roll"});
          pos(a["stiffness"], P + ".stiffness", sp.stiffness);
          nonneg(a["damping"], P + ".damping", sp.damping);
          pos(a["travel_bump"], P + ".travel_bump", sp.travel_bump);
          pos(a["travel_rebound"], P + ".travel_rebound", sp.travel_rebound);
          nonneg(a["anti_roll"], P + ".anti_roll", sp.anti_roll);
        }
      }
      if (v["brakes"]) {
        const YAML::Node n = v["brakes"];
        r.map(n, "vehicle.brakes", {"max_torque_front", "max_torque_rear", "lag", "rate_limit"});
        pos(n["max_torque_front"], "vehicle.brakes.max_torque_front", c.brake_max_front);
        nonneg(n["max_torque_rear"], "vehicle.brakes.max_torque_rear", c.brake_max_rear);
        nonneg(n["lag"], "vehicle.brakes.lag", c.brake_lag);
        nonneg(n["rate_limit"], "vehicle.brakes.rate_limit", c.brake_rate_limit);
      }
      if (v["driveline"]) {
        const YAML::Node n = v["driveline"];
        r.map(n, "vehicle.driveline", {"type", "front_share", "engine_torque"});
        if (n["type"]) c.driveline = r.choice(n["type"], "vehicle.driveline.type", {"fwd", "rwd", "awd"});
        if (n["front_share"]) {
          c.awd_front_share = r.number(n["front_share"], "vehicle.driveline.front_share");
          if (c.awd_front_share < 0.0 || c.awd_front_share > 1.0) r.fail(n["front_share"], "vehicle.driveline.front_share", "'vehicle.driveline.front_share' must lie in [0, 1]");
        }
        if (n["engine_torque"]) c.engine_torque = r.schedule(n["engine_torque"], "vehicle.driveline.engine_torque", Schedule::Kind::Linear, false, true);
      }
    }
  }

  // tire
  {
    const YAML::Node t = r.required(root, "", "tire");
    std::vector<std::string> keys = {"model", "B", "C", "D", "E", "Sh", "Sv", "mu0", "similarity",
                                     "relaxation_length", "low_speed_damping", "low_speed_velocity",
                                     "lateral", "combined", "lateral_relaxation_length"};
    for (int i = 0; i < 14; ++i) keys.push_back("b" + std::to_string(i));
    r.map(t, "tire", keys);
    const bool car = sc.vehicle.model == "car";
    if (!car) {
      for (const char* k : {"lateral", "combined", "lateral_relaxation_length"})
        if (t[k]) r.fail(t[k], std::string("tire.") + k, std::string("'tire.") + k + "' is for vehicle.model: car (the quarter car has no lateral force)");
    } else {
      const YAML::Node l = r.required(t, "tire", "lateral");
      std::vector<std::string> lk = {"model", "B", "C", "D", "E", "Sh", "Sv"};
      for (int i = 0; i < 18; ++i) lk.push_back("a" + std::to_string(i));
      r.map(l, "tire.lateral", lk);
      auto& lat = sc.tire.lat;
      const std::string lm = l["model"] ? r.choice(l["model"], "tire.lateral.model", {"magic_formula", "pacejka89"}) : "magic_formula";
      if (lm == "magic_formula") {
        for (int i = 0; i < 18; ++i) {
          const std::string k = "a" + std::to_string(i);
          if (l[k]) r.fail(l[k], "tire.lateral." + k, "'tire.lateral." + k + "' belongs to model pacejka89 (expected B, C, D, E, Sh, Sv for magic_formula)");
        }
        lat.model = tire::Model::Direct;
        lat.direct.B = r.positive(r.required(l, "tire.lateral", "B"), "tire.lateral.B");
        lat.direct.C = r.positive(r.required(l, "tire.lateral", "C"), "tire.lateral.C");
        lat.direct.D = r.positive(r.required(l, "tire.lateral", "D"), "tire.lateral.D");
        lat.direct.E = r.number(r.required(l, "tire.lateral", "E"), "tire.lateral.E");
        if (!(lat.direct.E <= 1.0)) r.fail(l["E"], "tire.lateral.E", "'tire.lateral.E' must be <= 1");
        if (l["Sh"]) lat.direct.Sh = r.number(l["Sh"], "tire.lateral.Sh");
        if (l["Sv"]) lat.direct.Sv = r.number(l["Sv"], "tire.lateral.Sv");
      } else {
        for (const char* k : {"B", "C", "D", "E", "Sh", "Sv"})
          if (l[k]) r.fail(l[k], std::string("tire.lateral.") + k, std::string("'tire.lateral.") + k + "' belongs to model magic_formula (expected a0..a17 for pacejka89)");
        lat.model = tire::Model::Pacejka89;
        for (int i = 0; i < 18; ++i) {
          const std::string k = "a" + std::to_string(i);
          lat.a89[static_cast<std::size_t>(i)] = r.number(r.required(l, "tire.lateral", k), "tire.lateral." + k);
        }
      }
      if (t["combined"]) {
        sc.tire.combined.method = r.choice(t["combined"], "tire.combined", {"friction_ellipse", "weighting_functions"}) == "friction_ellipse"
                                      ? tire::Combination::FrictionEllipse
                                      : tire::Combination::WeightingFunctions;
      }
      if (t["lateral_relaxation_length"]) sc.tire.lateral_relaxation_length = r.positive(t["lateral_relaxation_length"], "tire.lateral_relaxation_length");
    }
    auto& lon = sc.tire.lon;
    const std::string model = r.choice(r.required(t, "tire", "model"), "tire.model", {"magic_formula", "pacejka89"});
    if (model == "magic_formula") {
      lon.model = tire::Model::Direct;
      for (int i = 0; i < 14; ++i) {
        const std::string k = "b" + std::to_string(i);
        if (t[k]) r.fail(t[k], "tire." + k, "'tire." + k + "' belongs to model pacejka89 (expected B, C, D, E, Sh, Sv for magic_formula)");
      }
      lon.direct.B = r.positive(r.required(t, "tire", "B"), "tire.B");
      lon.direct.C = r.positive(r.required(t, "tire", "C"), "tire.C");
      lon.direct.D = r.positive(r.required(t, "tire", "D"), "tire.D");
      lon.direct.E = r.number(r.required(t, "tire", "E"), "tire.E");
      if (!(lon.direct.E <= 1.0)) r.fail(t["E"], "tire.E", "'tire.E' must be <= 1 (E > 1 folds the curve back)");
      if (t["Sh"]) lon.direct.Sh = r.number(t["Sh"], "tire.Sh");
      if (t["Sv"]) lon.direct.Sv = r.number(t["Sv"], "tire.Sv");
    } else {
      lon.model = tire::Model::Pacejka89;
      for (const char* k : {"B", "C", "D", "E", "Sh", "Sv"})
        if (t[k]) r.fail(t[k], std::string("tire.") + k, std::string("'tire.") + k + "' belongs to model magic_formula (expected b0..b13 for pacejka89)");
      for (int i = 0; i < 14; ++i) {
        const std::string k = "b" + std::to_string(i);
        lon.b89[static_cast<std::size_t>(i)] = r.number(r.required(t, "tire", k), "tire." + k);
      }
      if (!(lon.b89[0] > 0.0)) r.fail(t["b0"], "tire.b0", "'tire.b0' (shape factor C) must be > 0");
    }
    if (t["mu0"]) lon.mu0 = r.positive(t["mu0"], "tire.mu0");
    if (t["similarity"]) {
      lon.similarity = r.choice(t["similarity"], "tire.similarity", {"linear", "pacejka"}) == "linear"
                           ? tire::Similarity::Linear
                           : tire::Similarity::Pacejka;
    }
    sc.tire.lat.mu0 = lon.mu0;
    sc.tire.lat.similarity = lon.similarity;
    auto& tr = sc.tire.transient;
    if (t["relaxation_length"]) tr.relaxation_length = r.positive(t["relaxation_length"], "tire.relaxation_length");
    if (t["low_speed_velocity"]) tr.v_low = r.positive(t["low_speed_velocity"], "tire.low_speed_velocity");
    if (t["low_speed_damping"]) {
      const YAML::Node d = t["low_speed_damping"];
      if (d.IsScalar() && d.Scalar() == "auto") {
        sc.tire.damping_auto = true;
      } else {
        sc.tire.damping_auto = false;
        tr.damping = r.nonneg(d, "tire.low_speed_damping");
      }
    }
  }

  // road
  {
    const YAML::Node rd = r.required(root, "", "road");
    r.map(rd, "road", {"mu", "mu_zones", "areas", "grade"});
    if (!rd["mu"] && !rd["mu_zones"]) r.fail(rd, "road", "missing required key 'mu' in 'road' (expected mu: a number or a time schedule, or mu_zones)");
    if (rd["grade"]) {
      sc.road.grade = r.number(rd["grade"], "road.grade");
      if (std::abs(sc.road.grade) > 0.5) r.fail(rd["grade"], "road.grade", "'road.grade' must lie in [-0.5, 0.5] (rise per metre: 0.1 is 10 %)");
      if (sc.road.grade != 0.0 && sc.vehicle.model != "car") r.fail(rd["grade"], "road.grade", "'road.grade' needs vehicle.model: car");
    }
    if (rd["areas"]) {
      const YAML::Node al = rd["areas"];
      if (!al.IsSequence()) r.fail(al, "road.areas", "'road.areas' must be a list of areas");
      for (std::size_t i = 0; i < al.size(); ++i) {
        const std::string P = "road.areas[" + std::to_string(i) + "]";
        const YAML::Node a = al[i];
        r.map(a, P, {"x", "y", "mu", "split", "checkerboard"});
        FrictionArea fa;
        auto range = [&](const char* k, double& lo, double& hi) {
          if (!a[k]) return;
          const YAML::Node n = a[k];
          if (!n.IsSequence() || n.size() != 2) r.fail(n, P + "." + k, "'" + P + "." + k + "' must be [from, to] in m");
          lo = r.number(n[0], P + "." + k);
          hi = r.number(n[1], P + "." + k);
          if (!(hi > lo)) r.fail(n, P + "." + k, "'" + P + "." + k + "' must have to > from");
        };
        range("x", fa.x0, fa.x1);
        range("y", fa.y0, fa.y1);
        const int kinds = (a["mu"] ? 1 : 0) + (a["split"] ? 1 : 0) + (a["checkerboard"] ? 1 : 0);
        if (kinds != 1) r.fail(a, P, "'" + P + "' needs exactly one of mu (a rectangle), split or checkerboard");
        if (a["mu"]) {
          fa.kind = FrictionArea::Kind::Rectangle;
          fa.mu = r.positive(a["mu"], P + ".mu");
        } else if (a["split"]) {
          const YAML::Node sp = a["split"];
          r.map(sp, P + ".split", {"left", "right", "y"});
          fa.kind = FrictionArea::Kind::Split;
          fa.mu = r.positive(r.required(sp, P + ".split", "left"), P + ".split.left");
          fa.mu_b = r.positive(r.required(sp, P + ".split", "right"), P + ".split.right");
          if (sp["y"]) fa.y_split = r.number(sp["y"], P + ".split.y");
        } else {
          const YAML::Node cb = a["checkerboard"];
          if (!a["x"] || !a["y"]) r.fail(a, P, "'" + P + "': a checkerboard needs its x and y ranges ([from, to] in m)");
          r.map(cb, P + ".checkerboard", {"size", "mu"});
          fa.kind = FrictionArea::Kind::Checkerboard;
          fa.size = r.positive(r.required(cb, P + ".checkerboard", "size"), P + ".checkerboard.size");
          const YAML::Node m = r.required(cb, P + ".checkerboard", "mu");
          if (!m.IsSequence() || m.size() != 2) r.fail(m, P + ".checkerboard.mu", "'" + P + ".checkerboard.mu' must be [mu_a, mu_b]");
          fa.mu = r.positive(m[0], P + ".checkerboard.mu");
          fa.mu_b = r.positive(m[1], P + ".checkerboard.mu");
        }
        sc.road.areas.push_back(fa);
      }
    }
    if (rd["mu"]) sc.road.mu_time = r.schedule(rd["mu"], "road.mu", Schedule::Kind::Constant, true, false);
    if (rd["mu_zones"]) {
      if (rd["mu_zones"].IsScalar()) r.fail(rd["mu_zones"], "road.mu_zones", "'road.mu_zones' must be a list of [x_start m, mu] pairs");
      sc.road.has_zones = true;
      sc.road.mu_zones = r.schedule(rd["mu_zones"], "road.mu_zones", Schedule::Kind::Constant, true, false);
    }
  }

  // initial
  {
    const YAML::Node in = r.required(root, "", "initial");
    r.map(in, "initial", {"speed", "speed_kmh"});
    if (in["speed"] && in["speed_kmh"]) r.fail(in["speed_kmh"], "initial.speed_kmh", "give either 'initial.speed' (m/s) or 'initial.speed_kmh', not both");
    if (in["speed"]) sc.initial_speed = r.nonneg(in["speed"], "initial.speed");
    else if (in["speed_kmh"]) sc.initial_speed = r.nonneg(in["speed_kmh"], "initial.speed_kmh") / 3.6;
    else r.fail(in, "initial.speed", "missing required key 'speed' in 'initial' (m/s; or speed_kmh)");
  }

  // driver
  {
    const YAML::Node d = r.required(root, "", "driver");
    auto& dr = sc.driver;
    if (sc.vehicle.model != "car") {
      r.map(d, "driver", {"brake_torque", "drive_torque"});
      if (!d["brake_torque"] && !d["drive_torque"]) r.fail(d, "driver", "'driver' needs brake_torque or drive_torque (N m schedules)");
      if (d["brake_torque"]) dr.brake_torque = r.schedule(d["brake_torque"], "driver.brake_torque", Schedule::Kind::Linear, false, true);
      if (d["drive_torque"]) dr.drive_torque = r.schedule(d["drive_torque"], "driver.drive_torque", Schedule::Kind::Linear, false, false);
    } else {
      r.map(d, "driver", {"brake_pedal", "throttle", "steering"});
      auto unit = [&](const char* k, Schedule& out) {
        if (!d[k]) return;
        out = r.schedule(d[k], std::string("driver.") + k, Schedule::Kind::Linear, false, true);
        for (const auto& pt : out.points)
          if (pt.second > 1.0) r.fail(d[k], std::string("driver.") + k, std::string("'driver.") + k + "' values must lie in [0, 1]");
      };
      unit("brake_pedal", dr.brake_pedal);
      unit("throttle", dr.throttle);
      if (d["steering"]) {
        const YAML::Node st = d["steering"];
        if (st.IsMap()) {
          r.map(st, "driver.steering", {"mode", "y", "radius", "direction", "gain_heading", "gain_lateral", "gain_yaw_rate"});
          dr.steering_mode = r.choice(r.required(st, "driver.steering", "mode"), "driver.steering.mode", {"hold_heading", "line", "circle"});
          if (st["y"]) dr.line_y = r.number(st["y"], "driver.steering.y");
          if (st["radius"]) dr.circle_radius = r.positive(st["radius"], "driver.steering.radius");
          if (st["direction"]) dr.circle_left = r.choice(st["direction"], "driver.steering.direction", {"left", "right"}) == "left";
          if (st["gain_heading"]) dr.gain_heading = r.nonneg(st["gain_heading"], "driver.steering.gain_heading");
          if (st["gain_lateral"]) dr.gain_lateral = r.nonneg(st["gain_lateral"], "driver.steering.gain_lateral");
          if (st["gain_yaw_rate"]) dr.gain_yaw_rate = r.nonneg(st["gain_yaw_rate"], "driver.steering.gain_yaw_rate");
        } else {
          dr.steering = r.schedule(st, "driver.steering", Schedule::Kind::Linear, false, false);
        }
      }
    }
  }

  // controller (the car may override per axle: controller.front, controller.rear)
  if (root["controller"]) {
    const YAML::Node c = root["controller"];
    auto parse = [&](const YAML::Node& n, const std::string& P, ControllerSpec& cs, bool top) {
      std::vector<std::string> keys = {"type", "slip_ref", "slip_ref_traction", "K", "lambda", "smoothing",
                                       "filter_cutoff", "boundary_layer", "active", "model_error", "mu_min",
                                       "mu_max", "mu_init", "auto_threshold", "min_speed", "tcs_actuator",
                                       "hydraulic_lag", "torque_rate", "decel_threshold", "accel_threshold",
                                       "accel_threshold_high", "build_rate", "slow_build_rate", "release_rate"};
      if (top) {
        keys.push_back("rate");
        keys.push_back("front");
        keys.push_back("rear");
      }
      r.map(n, P, keys);
      auto& p = cs.smc;
      if (top || n["type"])
        cs.type = r.choice(top ? r.required(n, P, "type") : n["type"], P + ".type", {"none", "adaptive_smc", "bang_bang", "rule_based"});
      if (n["slip_ref"]) {
        const double v = r.in_open(n["slip_ref"], P + ".slip_ref", -1.0, 1.0);
        if (v == 0.0) r.fail(n["slip_ref"], P + ".slip_ref", "'" + P + ".slip_ref' must not be 0 (> 0 braking, < 0 traction)");
        p.slip_ref_braking.reset();
        p.slip_ref_traction.reset();
        if (v > 0.0) p.slip_ref_braking = v; else p.slip_ref_traction = v;
      }
      if (n["slip_ref_traction"]) {
        const double v = r.in_open(n["slip_ref_traction"], P + ".slip_ref_traction", -1.0, 0.0);
        if (n["slip_ref"] && p.slip_ref_traction && !p.slip_ref_braking)
          r.fail(n["slip_ref_traction"], P + ".slip_ref_traction", "slip_ref is already the traction reference (negative); give slip_ref_traction only with a positive slip_ref");
        p.slip_ref_traction = v;
      }
      if (n["K"]) {
        if (n["K"].IsScalar() && n["K"].Scalar() == "auto") p.K.reset();
        else p.K = r.positive(n["K"], P + ".K");
      }
      if (n["lambda"]) p.lambda = r.positive(n["lambda"], P + ".lambda");
      if (n["smoothing"]) p.smoothing = r.choice(n["smoothing"], P + ".smoothing", {"low_pass", "boundary_layer"}) == "low_pass" ? ctrl::Smoothing::LowPass : ctrl::Smoothing::BoundaryLayer;
      if (n["filter_cutoff"]) p.filter_cutoff = r.positive(n["filter_cutoff"], P + ".filter_cutoff");
      if (n["boundary_layer"]) p.boundary_layer = r.positive(n["boundary_layer"], P + ".boundary_layer");
      if (n["active"]) {
        const YAML::Node a = n["active"];
        if (a.IsScalar() && a.Scalar() == "auto") {
          p.active_from.reset();
          p.active_until.reset();
        } else {
          if (!a.IsSequence() || a.size() != 2) r.fail(a, P + ".active", "'" + P + ".active' must be [t_on, t_off] in s, or auto");
          const double t0 = r.number(a[0], P + ".active"), t1 = r.number(a[1], P + ".active");
          if (!(t1 > t0)) r.fail(a, P + ".active", "'" + P + ".active' must have t_off > t_on");
          p.active_from = t0;
          p.active_until = t1;
        }
      }
      if (n["model_error"]) p.model_error = r.in_open(n["model_error"], P + ".model_error", -1.0, 10.0);
      if (n["rate"]) cs.rate = r.positive(n["rate"], P + ".rate");
      if (n["mu_min"]) p.mu_min = r.positive(n["mu_min"], P + ".mu_min");
      if (n["mu_max"]) p.mu_max = r.positive(n["mu_max"], P + ".mu_max");
      if (!(p.mu_max > p.mu_min)) r.fail(n, P + ".mu_max", "'" + P + ".mu_max' must be greater than mu_min");
      if (n["mu_init"]) {
        p.mu_init = r.positive(n["mu_init"], P + ".mu_init");
        if (*p.mu_init < p.mu_min || *p.mu_init > p.mu_max) r.fail(n["mu_init"], P + ".mu_init", "'" + P + ".mu_init' must lie in [mu_min, mu_max]");
      }
      if (n["auto_threshold"]) p.auto_threshold = r.nonneg(n["auto_threshold"], P + ".auto_threshold");
      if (n["min_speed"]) p.min_speed = r.nonneg(n["min_speed"], P + ".min_speed");
      if (n["tcs_actuator"]) cs.tcs_actuator = r.choice(n["tcs_actuator"], P + ".tcs_actuator", {"brake", "engine"});
      // Baselines (docs/model.md): slip_ref is their slip threshold when given; they are ABS only.
      if (n["slip_ref"]) {
        const double v = n["slip_ref"].as<double>();
        if (v > 0.0) cs.bang_bang.slip_ref = cs.rule_based.slip_threshold = v;
        else if (cs.type == "bang_bang" || cs.type == "rule_based")
          r.fail(n["slip_ref"], P + ".slip_ref", "'" + P + ".slip_ref' must be > 0: " + cs.type + " is an ABS (braking) controller");
      }
      if (n["min_speed"]) cs.bang_bang.min_speed = cs.rule_based.min_speed = p.min_speed;
      if (n["hydraulic_lag"]) cs.bang_bang.hydraulic_lag = r.positive(n["hydraulic_lag"], P + ".hydraulic_lag");
      if (n["torque_rate"]) cs.bang_bang.torque_rate = r.positive(n["torque_rate"], P + ".torque_rate");
      auto& rb = cs.rule_based;
      if (n["decel_threshold"]) rb.decel_threshold = r.positive(n["decel_threshold"], P + ".decel_threshold");
      if (n["accel_threshold"]) rb.accel_threshold = r.positive(n["accel_threshold"], P + ".accel_threshold");
      if (n["accel_threshold_high"]) rb.accel_threshold_high = r.positive(n["accel_threshold_high"], P + ".accel_threshold_high");
      if (!(rb.accel_threshold_high > rb.accel_threshold)) {
        const char* k = n["accel_threshold_high"] ? "accel_threshold_high" : "accel_threshold";
        r.fail(n[k] ? n[k] : n, P + "." + k, "'" + P + ".accel_threshold_high' (+A) must exceed accel_threshold (+a)");
      }
      if (n["build_rate"]) rb.build_rate = r.positive(n["build_rate"], P + ".build_rate");
      if (n["slow_build_rate"]) rb.slow_build_rate = r.positive(n["slow_build_rate"], P + ".slow_build_rate");
      if (n["release_rate"]) rb.release_rate = r.positive(n["release_rate"], P + ".release_rate");
    };
    parse(c, "controller", sc.controller, true);
    ControllerSpec base = sc.controller;
    sc.controller_rear = base;
    if ((c["front"] || c["rear"]) && sc.vehicle.model != "car")
      r.fail(c["front"] ? c["front"] : c["rear"], "controller.front", "per-axle controllers (controller.front, controller.rear) need vehicle.model: car");
    if (c["front"]) parse(c["front"], "controller.front", sc.controller, false);
    if (c["rear"]) parse(c["rear"], "controller.rear", sc.controller_rear, false);
  } else {
    sc.controller_rear = sc.controller;
  }

  // sim
  {
    const YAML::Node s = r.required(root, "", "sim");
    r.map(s, "sim", {"plant", "dt", "duration", "stop_speed", "run_after_stop", "output_rate", "solver_iterations"});
    auto& sim = sc.sim;
    if (s["plant"]) sim.plant = r.choice(s["plant"], "sim.plant", {"bullet", "bullet_hinge", "ode"});
    if (sim.plant == "ode" && sc.vehicle.model == "car")
      r.fail(s["plant"], "sim.plant", "'sim.plant: ode' is the quarter car's reference plant (eqs. 1-2); the car runs on bullet");
    if (sim.plant == "bullet_hinge" && sc.vehicle.model == "car")
      r.fail(s["plant"], "sim.plant", "'sim.plant: bullet_hinge' is a quarter-car formulation; the car runs on bullet");
    if (s["dt"]) sim.dt = r.positive(s["dt"], "sim.dt");
    if (sim.dt > 0.01) r.fail(s["dt"], "sim.dt", "'sim.dt' must be at most 0.01 s (the tire and brake dynamics need a step of milliseconds)");
    sim.duration = r.positive(r.required(s, "sim", "duration"), "sim.duration");
    if (s["stop_speed"]) sim.stop_speed = r.nonneg(s["stop_speed"], "sim.stop_speed");
    if (s["run_after_stop"]) sim.run_after_stop = r.nonneg(s["run_after_stop"], "sim.run_after_stop");
    if (s["solver_iterations"]) {
      const double it = r.number(s["solver_iterations"], "sim.solver_iterations");
      if (!(it >= 1.0 && it <= 1000.0) || it != std::floor(it))
        r.fail(s["solver_iterations"], "sim.solver_iterations", "'sim.solver_iterations' must be a whole number in [1, 1000], got " + s["solver_iterations"].Scalar());
      sim.solver_iterations = static_cast<int>(it);
    }
    if (s["output_rate"]) sim.output_rate = r.positive(s["output_rate"], "sim.output_rate");
    const double ticks = sim.duration / sim.dt;
    if (ticks > 1e9) r.fail(s["duration"], "sim.duration", "'sim.duration' / 'sim.dt' exceeds 1e9 steps");
    const double ratio = 1.0 / (sc.controller.rate * sim.dt);
    if (std::abs(ratio - std::round(ratio)) > 1e-6 || std::round(ratio) < 1.0)
      r.fail(root["controller"] && root["controller"]["rate"] ? root["controller"]["rate"] : s, "controller.rate",
             "'controller.rate' must make the control period a whole number of physics steps (1 / (rate * dt) = " +
                 std::to_string(ratio) + ")");
    if (sim.output_rate) {
      const double q = 1.0 / (*sim.output_rate * sim.dt);
      if (std::abs(q - std::round(q)) > 1e-6 || std::round(q) < 1.0)
        r.fail(s["output_rate"], "sim.output_rate", "'sim.output_rate' must make the output period a whole number of physics steps");
    }
  }

  if (root["metrics"]) {
    const YAML::Node m = root["metrics"];
    r.map(m, "metrics", {"slip_band", "settle_time", "window", "rest_settle", "adhesion_utilisation"});
    if (m["adhesion_utilisation"]) sc.metrics.adhesion_utilisation = r.boolean(m["adhesion_utilisation"], "metrics.adhesion_utilisation");
    if (m["rest_settle"]) sc.metrics.rest_settle = r.nonneg(m["rest_settle"], "metrics.rest_settle");
    if (m["window"]) {
      const YAML::Node w = m["window"];
      if (!w.IsSequence() || w.size() != 2) r.fail(w, "metrics.window", "'metrics.window' must be [t_from, t_to] in s");
      sc.metrics.window_from = r.nonneg(w[0], "metrics.window");
      sc.metrics.window_to = r.nonneg(w[1], "metrics.window");
      if (!(*sc.metrics.window_to > *sc.metrics.window_from)) r.fail(w, "metrics.window", "'metrics.window' must have t_to > t_from");
    }
    if (m["slip_band"]) sc.metrics.slip_band = r.positive(m["slip_band"], "metrics.slip_band");
    if (m["settle_time"]) sc.metrics.settle_time = r.nonneg(m["settle_time"], "metrics.settle_time");
  }

  if (root["render"]) {
    const YAML::Node m = root["render"];
    r.map(m, "render", {"fps", "width", "height", "camera", "hud"});
    auto& rs = sc.render;
    rs.enabled = true;
    if (m["fps"]) rs.fps = r.positive(m["fps"], "render.fps");
    auto px = [&](const char* k, int& out) {
      if (!m[k]) return;
      const double v = r.positive(m[k], std::string("render.") + k);
      if (v != std::floor(v) || v < 16 || v > 7680) r.fail(m[k], std::string("render.") + k, std::string("'render.") + k + "' must be a whole number of pixels in [16, 7680]");
      out = static_cast<int>(v);
    };
    px("width", rs.width);
    px("height", rs.height);
    if (m["camera"]) rs.camera = r.choice(m["camera"], "render.camera", {"chase", "side", "top", "trackside"});
    if (m["hud"]) rs.hud = r.boolean(m["hud"], "render.hud");
  }

  if (root["expect"]) {
    const YAML::Node e = root["expect"];
    r.map(e, "expect", metric_names());
    for (auto it = e.begin(); it != e.end(); ++it) {
      const std::string name = it->first.Scalar();
      const std::string path = "expect." + name;
      const YAML::Node b = it->second;
      r.map(b, path, {"min", "max"});
      Expectation x;
      x.metric = name;
      if (b["min"]) x.min = r.number(b["min"], path + ".min");
      if (b["max"]) x.max = r.number(b["max"], path + ".max");
      if (!x.min && !x.max) r.fail(b, path, "'" + path + "' needs min or max");
      if (x.min && x.max && *x.min > *x.max) r.fail(b, path, "'" + path + "': min > max");
      const YAML::Mark mk = it->first.Mark();
      x.where = file + ":" + std::to_string(mk.line + 1) + ":" + std::to_string(mk.column + 1);
      sc.expect.push_back(x);
    }
  }

  // The controller's model is the plant's (the model error is applied inside it).
  auto& mdl = sc.controller.smc.model;
  mdl.mass = sc.vehicle.mass;
  mdl.wheel_inertia = sc.vehicle.wheel_inertia;
  mdl.wheel_radius = sc.vehicle.wheel_radius;
  mdl.air_drag = sc.vehicle.air_drag;
  mdl.c1 = sc.vehicle.c1;
  mdl.c2 = sc.vehicle.c2;
  mdl.viscous_friction = sc.vehicle.wheel_viscous_friction;
  mdl.tire = sc.tire.lon;
  mdl.tire.similarity = tire::Similarity::Linear;  // the law assumes eq. (10)
  sc.controller.smc.max_brake_torque = sc.vehicle.max_brake_torque;
  for (ControllerSpec* cs : {&sc.controller, &sc.controller_rear})
    cs->bang_bang.max_brake_torque = cs->rule_based.max_brake_torque = sc.vehicle.max_brake_torque;
  auto& mdl_r = sc.controller_rear.smc.model;
  mdl_r = mdl;
  sc.controller_rear.smc.max_brake_torque = sc.vehicle.max_brake_torque;
  if (sc.vehicle.model == "car") {
    // Each wheel's controller models the corner it sits on: its static share of
    // the mass (front M b / 2L, rear M a / 2L) and a quarter of the drag.
    const auto& c = sc.vehicle.car;
    mdl.mass = sc.vehicle.mass * (c.wheelbase - c.cg_to_front) / (2.0 * c.wheelbase);
    mdl_r.mass = sc.vehicle.mass * c.cg_to_front / (2.0 * c.wheelbase);
    mdl.air_drag = mdl_r.air_drag = sc.vehicle.air_drag / 4.0;
  }
  return sc;
}

}  // namespace tl
