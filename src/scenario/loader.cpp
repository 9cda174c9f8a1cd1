// The scenario loader: YAML text -> a checked Scenario. The keys, their checks
// and their documentation are the describe() functions next to each struct
// (scenario.hpp, the controllers' headers); this file reads the few keys whose
// shape is their own (lists of areas, the initial speed, per-axle controllers,
// expectations), applies presets and --set overrides, and runs the rules that
// span sections (rules.cpp). Derived values: derive.cpp.
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "field_reader.hpp"
#include "presets.hpp"
#include "reader.hpp"
#include "rules.hpp"
#include "tractionlab/controllers/plugin.hpp"
#include "tractionlab/scenario/registry.hpp"
#include "tractionlab/scenario/schema.hpp"
#include "tractionlab/sim/metrics.hpp"

namespace tl {
namespace {

constexpr std::size_t kMaxScenarioBytes = 16u << 20;  // a scenario is text; anything larger is not one

// --set key.path=value: the value (YAML) replaces or adds the key; the maps on
// the way are created (and remembered, for messages about them).
void apply_override(YAML::Node& root, const Override& o, std::set<std::string>& created) {
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set " + o.path + "=" + o.value + ": value is not valid YAML (" + e.msg + ")");
  }
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (;;) {
    const std::size_t dot = o.path.find('.', from);
    const std::string p = o.path.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    if (p.empty()) throw ScenarioError("--set " + o.path + "=" + o.value + ": empty key in path (expected key.path=value)");
    parts.push_back(p);
    if (dot == std::string::npos) break;
    from = dot + 1;
  }
  YAML::Node cur = root;
  std::string path;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    path += (path.empty() ? "" : ".") + parts[i];
    if (cur[parts[i]] && !cur[parts[i]].IsMap())
      throw ScenarioError("--set " + o.path + "=" + o.value + ": '" + parts[i] + "' is not a mapping");
    if (!cur[parts[i]]) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      created.insert(path);
    }
    YAML::Node next = cur[parts[i]];
    cur.reset(next);
  }
  if (!cur[parts.back()]) created.insert(o.path);
  cur[parts.back()] = value;
}

const std::vector<std::string>& keys_of() {
  // The top-level keys, in the order of describe(Scenario): the schema is fixed, so
  // built once (a sweep loads a scenario per run: this was a quarter of a load).
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& row : schema_rows())
      if (row.path.find('.') == std::string::npos) k.push_back(row.path);
    return k;
  }();
  return keys;
}

void read_areas(const Reader& r, const YAML::Node& rd, Road& road) {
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
      // The cell index must stay a small whole number: at most 1e9 cells along a side.
      if (std::max(fa.x1 - fa.x0, fa.y1 - fa.y0) / fa.size > 1e9)
        r.fail(cb["size"], P + ".checkerboard.size",
               "'" + P + ".checkerboard.size' is too small for its area (expected at most 1e9 squares along a side)");
      const YAML::Node m = r.required(cb, P + ".checkerboard", "mu");
      if (!m.IsSequence() || m.size() != 2) r.fail(m, P + ".checkerboard.mu", "'" + P + ".checkerboard.mu' must be [mu_a, mu_b]");
      fa.mu = r.positive(m[0], P + ".checkerboard.mu");
      fa.mu_b = r.positive(m[1], P + ".checkerboard.mu");
    }
    road.areas.push_back(fa);
  }
}

// Where a controller section's plugin keys were written (for the plugin's messages).
struct PluginNodes {
  YAML::Node section, library, params;  // library, params: only where has_library, has_params
  bool has_library = false, has_params = false;
  std::string path = "controller";
  const YAML::Node& library_or_section() const { return has_library ? library : section; }
};

void read_controller(const Reader& r, const YAML::Node& c, Scenario& sc, PluginNodes& front, PluginNodes& rear) {
  const unsigned model = sc.car() ? kCar : kQuarterCar;
  std::vector<std::string> type_names;
  for (const auto& row : controller_names()) type_names.push_back(row.name);
  auto parse = [&](const YAML::Node& n, const std::string& P, ControllerSpec& cs, bool top) {
    if (!n.IsMap()) r.map(n, P, {});
    if (top || n["type"])
      cs.type = find_named(controller_names(), r.choice(top ? r.required(n, P, "type") : n["type"], P + ".type", type_names))->value;
    FieldReader fr(r, model);
    std::vector<std::string> extra;
    if (top) extra = {"rate", "delay", "front", "rear"};
    fr.read_section(n, P, [&] { describe(fr, cs); }, extra);
    if (top && n["rate"]) cs.rate = r.positive(n["rate"], P + ".rate");
    if (top && n["delay"]) cs.delay = r.nonneg(n["delay"], P + ".delay");
  };
  auto nodes = [&](const YAML::Node& n, const std::string& P, PluginNodes& pn) {
    pn.section = n;
    pn.path = P;
    if (n["library"]) pn.library = n["library"], pn.has_library = true;
    if (n["params"]) pn.params = n["params"], pn.has_params = true;
  };
  parse(c, "controller", sc.controller, true);
  nodes(c, "controller", front);
  rear = front;
  sc.controller_rear = sc.controller;
  if ((c["front"] || c["rear"]) && !sc.car())
    r.fail(c["front"] ? c["front"] : c["rear"], "controller.front", "per-axle controllers (controller.front, controller.rear) need vehicle.model: car");
  for (ControllerSpec* cs : {&sc.controller, &sc.controller_rear}) {
    cs->rate = sc.controller.rate;
    cs->delay = sc.controller.delay;
  }
  if (c["front"]) parse(c["front"], "controller.front", sc.controller, false), nodes(c["front"], "controller.front", front);
  if (c["rear"]) parse(c["rear"], "controller.rear", sc.controller_rear, false), nodes(c["rear"], "controller.rear", rear);
}

// The plugin library a scenario names: a path (with a '/') relative to the scenario's
// folder; a bare name (NAME, NAME.so or libNAME.so) in the scenario's folder, then in
// each folder of TRACTIONLAB_PLUGIN_PATH, then in the plugin folders of this
// executable (build tree: its folder's plugins/; install: LIBDIR/tractionlab/plugins).
std::string find_plugin(const Reader& r, const PluginNodes& pn, const std::string& lib) {
  namespace fs = std::filesystem;
  const std::string key = pn.path + ".library";
  const YAML::Node& at = pn.library_or_section();
  if (lib.empty())
    r.fail(at, key, "'" + key + "' is required with type plugin (expected the plugin's shared library: a path relative to "
                    "the scenario, or a name searched in TRACTIONLAB_PLUGIN_PATH; docs/plugins.md)");
  const fs::path here = fs::path(r.file()).parent_path();
  if (lib.find('/') != std::string::npos) {
    fs::path p(lib);
    if (p.is_relative()) p = here / p;
    return p.lexically_normal().string();
  }
  std::vector<fs::path> dirs{here.empty() ? fs::path(".") : here};
  if (const char* env = std::getenv("TRACTIONLAB_PLUGIN_PATH")) {
    std::string list = env;
    for (std::size_t from = 0; from <= list.size();) {
      const std::size_t colon = std::min(list.find(':', from), list.size());
      if (colon > from) dirs.emplace_back(list.substr(from, colon - from));
      from = colon + 1;
    }
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path() / "plugins");
#ifdef TL_PLUGIN_INSTALL_RELDIR
    dirs.push_back((exe.parent_path() / TL_PLUGIN_INSTALL_RELDIR).lexically_normal());
#endif
  }
  std::vector<std::string> names{lib};
  if (lib.size() < 3 || lib.compare(lib.size() - 3, 3, ".so") != 0) names = {lib + ".so", "lib" + lib + ".so"};
  std::string tried;
  for (const auto& d : dirs) {
    for (const auto& n : names) {
      const fs::path p = (d / n).lexically_normal();
      if (fs::is_regular_file(p, ec)) return p.string();
    }
    tried += (tried.empty() ? "" : ", ") + d.string();
  }
  r.fail(at, key, "'" + key + "': no plugin library " + names.front() + (names.size() > 1 ? " or " + names.back() : "") +
                  " in " + tried + " (expected a path relative to the scenario, or a name in a folder of TRACTIONLAB_PLUGIN_PATH)");
}

// Loads each axle's plugin and creates (then destroys) an instance per wheel, so that
// a missing library, a bad ABI or parameters the plugin refuses are bad input now,
// before anything is written. A library given with type none is loaded too (compare
// --controllers plugin, a sweep's arm off).
void load_plugins(const Reader& r, Scenario& sc, const PluginNodes& front, const PluginNodes& rear) {
  const int n = sc.car() ? 4 : 1;
  for (int axle = 0; axle < (sc.car() ? 2 : 1); ++axle) {
    ControllerSpec& cs = axle == 0 ? sc.controller : sc.controller_rear;
    const PluginNodes& pn = axle == 0 ? front : rear;
    if (cs.type != ControllerType::Plugin && (cs.type != ControllerType::None || cs.library.empty())) continue;
    const std::string key = pn.path + ".library";
    const std::string path = find_plugin(r, pn, cs.library);
    try {
      cs.plugin = ctrl::PluginLibrary::open(path);
    } catch (const ctrl::PluginError& e) {
      r.fail(pn.library_or_section(), key, "'" + key + "': " + e.what());
    }
    const int first = sc.car() ? 2 * axle : 0, last = sc.car() ? first + 2 : n;
    for (int w = first; w < last; ++w) {
      try {
        const ctrl::PluginController probe(cs.plugin, plugin_setup(sc, cs, w));
        cs.plugin_diagnostics = probe.diagnostic_names().size();
      } catch (const ctrl::PluginError& e) {
        const std::string pk = pn.has_params ? pn.path + ".params" : key;
        r.fail(pn.has_params ? pn.params : pn.library_or_section(), pk, "'" + pk + "': " + e.what());
      }
    }
  }
  // The rear axle inherits the front's library: the same handle.
  if (!sc.car()) sc.controller_rear = sc.controller;
}

void read_expect(const Reader& r, const YAML::Node& e, const std::string& file, Scenario& sc,
                 const std::vector<std::string>* where) {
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
    if (where && sc.expect.size() < where->size()) {
      x.where = (*where)[sc.expect.size()];
    } else {
      const YAML::Mark mk = it->first.Mark();
      x.where = file + ":" + std::to_string(mk.line + 1) + ":" + std::to_string(mk.column + 1);
    }
    sc.expect.push_back(x);
  }
}

// tire.file of model tir: relative to the scenario file; a malformed .tir is bad input
// like a malformed scenario (its own FILE:LINE:COL).
void read_tir_file(const Reader& r, const YAML::Node& tire, TireSpec& t, const std::string& P) {
  const YAML::Node fn = tire["file"];
  const std::string& name = t.tir_file;
  if (name.empty()) r.fail(fn, P + ".file", "'" + P + ".file' is empty (expected the path of a .tir file, relative to the scenario)");
  std::filesystem::path path(name);
  if (path.is_relative()) path = std::filesystem::path(r.file()).parent_path() / path;
  try {
    t.tir = std::make_shared<const tire::TirFile>(tire::read_tir(path.lexically_normal().string()));
  } catch (const tire::TirError& e) {
    throw ScenarioError(e.what());  // FILE:LINE:COL of the .tir: what (expected ...)
  }
  if (t.tir_pressure && !(*t.tir_pressure > 0.0)) r.fail(tire["pressure"], P + ".pressure", "'" + P + ".pressure' must be > 0 (Pa)");
}

// One tire section at `P` ("tire", or "tire.front" / "tire.rear" of a car): its preset,
// the model (longitudinal, then the car's lateral) that decides the keys, the keys, the
// .tir file.
void read_tire_section(const Reader& r, FieldReader& fr, bool car, YAML::Node tire, const std::string& P, TireSpec& t) {
  if (P != "tire" && tire.IsMap())
    for (const char* k : {"front", "rear"})
      if (tire[k]) r.fail(tire[k], P + "." + k, "'" + P + "." + k + "': per-axle tires do not nest (expected the keys of one tire section)");
  if (tire.IsMap() && tire["preset"]) {
    const Preset p = find_preset(r, tire["preset"], P + ".preset", "tire");
    merge_into(tire, p.root["tire"]);
  }
  if (tire.IsMap()) {
    std::vector<std::string> lon_names, names;
    for (const auto& row : kLonTireModels) lon_names.push_back(row.name);
    for (const auto& row : kTireModels) names.push_back(row.name);
    if (tire["model"]) {
      t.model = find_named(std::span<const Named<TireModel>>(kLonTireModels), r.choice(tire["model"], P + ".model", lon_names))->value;
      t.lon.model = t.model == TireModel::Pacejka89 ? tire::Model::Pacejka89
                    : t.model == TireModel::Table   ? tire::Model::Table
                                                    : tire::Model::Direct;
    }
    const YAML::Node lat = tire["lateral"];
    if (car && lat && lat.IsMap() && lat["model"])
      t.lat.model = find_named(std::span<const Named<tire::Model>>(kTireModels), r.choice(lat["model"], P + ".lateral.model", names))->value;
  }
  fr.read_section(tire, P, [&] { describe(fr, t); });
  if (t.is_tir()) read_tir_file(r, tire, t, P);
}

// Counts documents without building them, and remembers where the second starts.
class DocumentCounter final : public YAML::EventHandler {
 public:
  YAML::Mark second = YAML::Mark::null_mark();
  int documents = 0;
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 2) second = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

[[noreturn]] void fail_at(const std::string& file, const YAML::Mark& m, const std::string& what) {
  throw ScenarioError(file + ":" + std::to_string(m.is_null() ? 1 : m.line + 1) + ":" +
                      std::to_string(m.is_null() ? 1 : m.column + 1) + ": " + what);
}

YAML::Node parse_one_document(const std::string& text, const std::string& file) {
  // A scenario is text: a control character (a NUL byte, ...) is refused before the
  // parser sees it (yaml-cpp 0.7's LoadAll never returns on some such inputs).
  int line = 1, col = 1;
  for (unsigned char c : text) {
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", c);
      throw ScenarioError(file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": a control character (byte " +
                          hex + ") (expected text: a scenario is a YAML text file)");
    }
    if (c == '\n') ++line, col = 1;
    else ++col;
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
    // The same text as the last one found to be one document (a sweep loads its
    // file once a run) is not counted again.
    thread_local std::string last_single;
    if (text != last_single) {
      std::stringstream in(text);
      YAML::Parser parser(in);
      DocumentCounter counter;
      // At most two documents are looked at: the second is already an error.
      for (int i = 0; i < 2 && parser.HandleNextDocument(counter); ++i) {
      }
      if (counter.documents > 1)
        fail_at(file, counter.second, "a second YAML document (expected one scenario per file: nothing after a '---' line)");
      last_single = text;
    }
  } catch (const YAML::ParserException& e) {
    fail_at(file, e.mark, "not valid YAML: " + e.msg + " (expected a YAML mapping of scenario keys)");
  }
  return root;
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
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxScenarioBytes)
      throw ScenarioError(file + ":1:1: the file is larger than 16 MiB (expected a scenario: YAML text)");
  }
  if (in.bad()) throw ScenarioError(file + ":1:1: cannot read the file (expected a readable scenario file)");
  return load_scenario_text(text, file, overrides);
}

namespace {

YAML::Node parse_root(const std::string& text, const std::string& file) {
  YAML::Node root = parse_one_document(text, file);
  if (!root || root.IsNull()) throw ScenarioError(file + ":1:1: empty scenario (expected a YAML mapping with name, vehicle, tire, road, initial, driver, sim)");
  if (!root.IsMap()) {
    Reader r(file, {});
    r.fail(root, "", "the scenario must be a mapping of keys (expected name, vehicle, tire, road, ...)");
  }
  return root;
}

// The scenario from its parsed tree (changed: overrides, presets). expect_where: the
// locations of the expect entries, in order, where the tree's marks are not the
// text's (a clone: ParsedScenario).
Scenario read_applied(YAML::Node root, const std::string& file, const std::vector<Override>& overrides,
                      const std::set<std::string>& created, const std::vector<std::string>* expect_where,
                      KeyTrace* trace = nullptr);

Scenario read_scenario(YAML::Node root, const std::string& file, const std::vector<Override>& overrides,
                       const std::vector<std::string>* expect_where) {
  std::set<std::string> created;
  for (const auto& o : overrides) apply_override(root, o, created);
  return read_applied(root, file, overrides, created, expect_where);
}

// read_scenario after its overrides are in the tree (`created`: the paths they created).
// The quarter car's wheel mass where the vehicle section gives none.
void default_wheel_mass(const YAML::Node& vehicle, Scenario& sc) {
  if (!sc.car() && !vehicle["wheel_mass"]) sc.vehicle.wheel_mass = std::min(20.0, 0.1 * sc.vehicle.mass);
}

// The rules that read values of the scenario across sections, in read_applied's order,
// with the one value read_applied derives before them (ParsedScenario::known_valid runs
// them again on a scenario whose numbers it changed). A check that read_applied adds on
// values of the struct (not through the Reader) must be added here too.
void recheck_rules(const Reader& r, const YAML::Node& root, Scenario& sc) {
  const YAML::Node v = root["vehicle"], rd = root["road"], d = root["driver"];
  default_wheel_mass(v, sc);
  check_vehicle(r, v, sc);
  check_road(r, rd, sc);
  check_driver(r, d, sc);
  check_brakes(r, root, sc);
  check_timing(r, root, sc);
}

Scenario read_applied(YAML::Node root, const std::string& file, const std::vector<Override>& overrides,
                      const std::set<std::string>& created, const std::vector<std::string>* expect_where,
                      KeyTrace* trace) {
  Reader r(file, overrides, created);
  r.set_trace(trace);
  Scenario sc;
  sc.file = file;
  r.map(root, "", keys_of());
  sc.name = r.string(r.required(root, "", "name"), "name");
  check_name(r, root["name"], sc.name);
  if (root["description"]) sc.description = r.string(root["description"], "description");

  // vehicle: the model decides the keys; a car starts from its preset.
  const YAML::Node v = r.required(root, "", "vehicle");
  if (v.IsMap() && v["model"]) {
    std::vector<std::string> names;
    for (const auto& row : kVehicleModels) names.push_back(row.name);
    sc.vehicle.model = find_named(std::span<const Named<VehicleModel>>(kVehicleModels), r.choice(v["model"], "vehicle.model", names))->value;
  }
  const unsigned model = sc.car() ? kCar : kQuarterCar;
  YAML::Node vehicle = v, tire = root["tire"];  // the same nodes: presets fill them in
  if (sc.car() && v.IsMap()) {
    const YAML::Node pn = r.required(v, "vehicle", "preset");
    const Preset p = find_preset(r, pn, "vehicle.preset", "vehicle");
    sc.vehicle.preset = pn.IsScalar() ? pn.Scalar() : "";
    merge_into(vehicle, p.root["vehicle"]);
    if (!tire && p.root["tire"]) tire = p.root["tire"];
  }
  FieldReader fr(r, model);
  fr.read_section(vehicle, "vehicle", [&] { describe(fr, sc.vehicle); });
  default_wheel_mass(vehicle, sc);
  check_vehicle(r, vehicle, sc);

  // tire: one section for every wheel, or (car) tire: {front: SECTION, rear: SECTION}.
  if (!tire) r.required(root, "", "tire");
  const bool per_axle = tire.IsMap() && (tire["front"] || tire["rear"]);
  if (per_axle) {
    const YAML::Node first = tire["front"] ? tire["front"] : tire["rear"];
    if (!sc.car()) r.fail(first, tire["front"] ? "tire.front" : "tire.rear", "per-axle tires (tire.front, tire.rear) need vehicle.model: car");
    r.map(tire, "tire", {"front", "rear"});
    r.required(tire, "tire", "front");
    r.required(tire, "tire", "rear");
    read_tire_section(r, fr, sc.car(), tire["front"], "tire.front", sc.tire);
    TireSpec rear;
    read_tire_section(r, fr, sc.car(), tire["rear"], "tire.rear", rear);
    sc.tire_rear = std::move(rear);
  } else {
    read_tire_section(r, fr, sc.car(), tire, "tire", sc.tire);
  }

  // road
  const YAML::Node rd = r.required(root, "", "road");
  fr.read_section(rd, "road", [&] { describe(fr, sc.road); });
  if (rd["areas"]) read_areas(r, rd, sc.road);
  if (rd["mu_zones"]) {
    if (rd["mu_zones"].IsScalar()) r.fail(rd["mu_zones"], "road.mu_zones", "'road.mu_zones' must be a list of [x_start m, mu] pairs");
    sc.road.has_zones = true;
    sc.road.mu_zones = r.schedule(rd["mu_zones"], "road.mu_zones", Schedule::Kind::Constant, true, false);
  }
  check_road(r, rd, sc);

  // initial
  {
    const YAML::Node in = r.required(root, "", "initial");
    r.map(in, "initial", {"speed", "speed_kmh"});
    if (in["speed"] && in["speed_kmh"]) r.fail(in["speed_kmh"], "initial.speed_kmh", "give either 'initial.speed' (m/s) or 'initial.speed_kmh', not both");
    if (in["speed"]) sc.initial_speed = r.nonneg(in["speed"], "initial.speed");
    else if (in["speed_kmh"]) sc.initial_speed = r.nonneg(in["speed_kmh"], "initial.speed_kmh") / 3.6;
    else r.fail(in, "initial.speed", "missing required key 'speed' in 'initial' (m/s; or speed_kmh)");
  }

  // driver (the car's steering: a schedule, or a closed-loop driver)
  const YAML::Node d = r.required(root, "", "driver");
  fr.read_section(d, "driver", [&] { describe(fr, sc.driver); });
  if (sc.car() && d["steering"]) {
    const YAML::Node st = d["steering"];
    if (st.IsMap()) fr.read_section(st, "driver.steering", [&] { describe_steering(fr, sc.driver); });
    else sc.driver.steering = r.schedule(st, "driver.steering", Schedule::Kind::Linear, false, false);
  }
  check_driver(r, d, sc);

  PluginNodes plugin_front, plugin_rear;
  if (root["controller"]) read_controller(r, root["controller"], sc, plugin_front, plugin_rear);
  else sc.controller_rear = sc.controller;

  if (root["sensors"]) {
    fr.read_section(root["sensors"], "sensors", [&] { describe(fr, sc.sensors); });
    sc.sensors.enabled = true;
  }
  if (root["brakes"]) fr.read_section(root["brakes"], "brakes", [&] { describe(fr, sc.brakes); });
  check_brakes(r, root, sc);

  const YAML::Node s = r.required(root, "", "sim");
  fr.read_section(s, "sim", [&] { describe(fr, sc.sim); });
  if (root["metrics"]) fr.read_section(root["metrics"], "metrics", [&] { describe(fr, sc.metrics); });
  if (root["render"]) {
    fr.read_section(root["render"], "render", [&] { describe(fr, sc.render); });
    sc.render.enabled = true;
  }
  check_timing(r, root, sc);
  if (root["expect"]) read_expect(r, root["expect"], file, sc, expect_where);

  derive(sc);
  load_plugins(r, sc, plugin_front, plugin_rear);  // last: every other key is checked before a plugin's code runs
  if (trace) {
    const char* base = reinterpret_cast<const char*>(&sc);
    for (auto& k : trace->keys) {
      const char* at = static_cast<const char*>(k.at);
      k.offset = at && at >= base && at < base + sizeof(Scenario) ? at - base : -1;
      k.at = nullptr;
    }
  }
  return sc;
}

}  // namespace

Scenario load_scenario_text(const std::string& text, const std::string& file, const std::vector<Override>& overrides) {
  return read_scenario(parse_root(text, file), file, overrides, nullptr);
}

// The text is parsed once; a load clones the tree (yaml-cpp's clone keeps no marks:
// the only marks a load that succeeds uses are the expect entries', kept here) and
// reads it. A load that fails is done again from the text, so that its message and
// its FILE:LINE:COL are those of load_scenario_text; so is one whose overrides write
// into expect (their locations would not be the base's).
//
// A sweep's runs differ only in the values of the same overrides: the clone with a
// run's overrides applied is kept (a "work tree", one per list of override paths,
// at most kWorkTrees), and the next run with the same paths writes its values into
// it in place (a number into the scalar node the same override wrote before) and
// reads it again; no clone, no YAML parse of the values. This gives the tree a
// clone and apply_override would give, because reading a tree changes it only where
// a preset is merged into it (merge_into): texts with a preset key, and overrides
// of one, always take the clone. (The lookups of absent keys leave entries without
// a value in yaml-cpp's maps; they are not iterated, not counted, and read as
// absent, as in a fresh clone.) The writes are in place: the tree's memory does not
// grow with the runs.
struct ParsedScenario::Impl {
  std::string text, file;
  std::optional<YAML::Node> root;  // none: the text does not parse into a mapping
  std::vector<std::string> expect_where;
  bool reusable = false;  // no preset key in the text: reading leaves a tree as it was

  struct WorkTree {
    YAML::Node tree;
    std::vector<Override> applied;  // the overrides in the tree now (paths and values)
    std::vector<YAML::Node> leaves;  // the node each of them wrote
    std::set<std::string> created;
    std::uint64_t used = 0;
  };
  static constexpr std::size_t kWorkTrees = 4;
  mutable std::mutex work_mutex;  // a worker is one thread; another thread clones instead
  mutable std::vector<WorkTree> work;
  mutable std::uint64_t clock = 0;

  // The last load through check_load() that succeeded from a work tree, and what it
  // did with the overrides' keys: known_valid()'s reference. Always a consistent
  // triple (the overrides, the scenario they gave, the tree it was read from): a
  // known_valid() that changes its numbers and then fails drops it.
  struct Checked {
    std::vector<Override> applied;
    std::vector<KeyTrace::Key> keys;  // one per override, in order
    std::vector<std::string> rule_sections;
    Scenario sc;
    YAML::Node tree;
    std::set<std::string> created;
  };
  mutable std::optional<Checked> checked;

  // The run's scenario from a work tree; nullopt where none applies (the caller clones).
  // remember: keep it as `checked` (where known_valid() can use it).
  std::optional<Scenario> load_reusing(const std::vector<Override>& overrides, bool remember) const;
  Scenario load(const std::vector<Override>& overrides, bool remember) const;
  void remember_checked(const std::vector<Override>& overrides, const KeyTrace& trace, const Scenario& sc, const YAML::Node& tree,
                        const std::set<std::string>& created) const;
  // known_valid(); out: also the scenario a load would give (see there).
  bool patch(const std::vector<Override>& overrides, std::optional<Scenario>* out) const;
};

namespace {

bool has_preset_key(const YAML::Node& root) {
  auto has = [](const YAML::Node& n) { return n && n.IsMap() && static_cast<bool>(n["preset"]); };
  const YAML::Node v = root["vehicle"], t = root["tire"];
  return has(v) || has(t) || (t && t.IsMap() && (has(t["front"]) || has(t["rear"])));
}

bool names_a_preset(const std::string& path) {
  return path == "preset" || path.rfind("preset.", 0) == 0 || path.find(".preset") != std::string::npos;
}

// The node at `path` (dotted keys through mappings) of a tree, or an invalid one.
std::optional<YAML::Node> leaf_at(const YAML::Node& root, const std::string& path) {
  YAML::Node cur = root;
  std::size_t from = 0;
  for (;;) {
    const std::size_t dot = path.find('.', from);
    const std::string k = path.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    if (!cur.IsMap()) return std::nullopt;
    const YAML::Node next = static_cast<const YAML::Node&>(cur)[k];
    if (!next) return std::nullopt;
    cur.reset(next);
    if (dot == std::string::npos) return cur;
    from = dot + 1;
  }
}

}  // namespace

std::optional<Scenario> ParsedScenario::Impl::load_reusing(const std::vector<Override>& overrides, bool remember) const {
  if (!reusable) return std::nullopt;
  for (const auto& o : overrides)
    if (names_a_preset(o.path)) return std::nullopt;
  std::unique_lock<std::mutex> lock(work_mutex, std::try_to_lock);
  if (!lock.owns_lock()) return std::nullopt;
  WorkTree* w = nullptr;
  for (auto& t : work) {
    bool same_paths = t.applied.size() == overrides.size();
    for (std::size_t i = 0; same_paths && i < overrides.size(); ++i) same_paths = t.applied[i].path == overrides[i].path;
    if (same_paths) w = &t;
  }
  if (w) {
    // The same paths: each value that changed must be a number, written into the
    // scalar node the override wrote before.
    for (std::size_t i = 0; w && i < overrides.size(); ++i)
      if (overrides[i].value != w->applied[i].value && (!parse_number(overrides[i].value) || !w->leaves[i].IsScalar())) w = nullptr;
    if (!w) {  // (a value of another shape: this list's tree is built again)
      for (auto it = work.begin(); it != work.end(); ++it)
        if (it->applied.size() == overrides.size()) {
          bool same_paths = true;
          for (std::size_t i = 0; same_paths && i < overrides.size(); ++i) same_paths = it->applied[i].path == overrides[i].path;
          if (same_paths) {
            work.erase(it);
            break;
          }
        }
    }
  }
  if (w) {
    for (std::size_t i = 0; i < overrides.size(); ++i)
      if (overrides[i].value != w->applied[i].value) {
        YAML::Node leaf = w->leaves[i];
        leaf = overrides[i].value;  // in place: set_scalar of the node
        w->applied[i].value = overrides[i].value;
      }
  } else {
    WorkTree t;
    t.tree = YAML::Clone(*root);
    for (const auto& o : overrides) apply_override(t.tree, o, t.created);  // throws: the caller loads from the text
    for (const auto& o : overrides) {
      std::optional<YAML::Node> leaf = leaf_at(t.tree, o.path);
      if (!leaf) return std::nullopt;  // (a value that removed its own path: {x: ~}, ...)
      t.leaves.push_back(*leaf);
    }
    t.applied = overrides;
    if (work.size() >= kWorkTrees)
      work.erase(std::min_element(work.begin(), work.end(), [](const WorkTree& a, const WorkTree& b) { return a.used < b.used; }));
    work.push_back(std::move(t));
    w = &work.back();
  }
  w->used = ++clock;
  try {
    if (!remember) return read_applied(w->tree, file, overrides, w->created, &expect_where);
    KeyTrace trace;
    for (const auto& o : overrides) trace.keys.push_back(KeyTrace::Key{o.path});
    Scenario sc = read_applied(w->tree, file, overrides, w->created, &expect_where, &trace);
    remember_checked(overrides, trace, sc, w->tree, w->created);
    return sc;
  } catch (...) {
    // The message comes from the text; the tree is dropped (nothing it holds is
    // known to be as a clone would be after a read that stopped half way).
    work.erase(work.begin() + (w - work.data()));
    throw;
  }
}

namespace {

// A key whose new number known_valid() can check alone: read once, as a number, by
// one simple field reader (its check: KeyTrace::Check) into a field of the Scenario,
// in a section without a rule of describe() (a rule's predicate may read any key of
// its section). The rules across sections read the struct: recheck_rules().
bool checkable_alone(const KeyTrace::Key& k, const std::vector<std::string>& rule_sections) {
  if (k.numbers != 1 || k.simple != 1 || k.others != 0 || k.offset < 0) return false;
  for (const auto& s : rule_sections)
    if (s.empty() || k.path.rfind(s + ".", 0) == 0) return false;
  return true;
}

// The simple field reader's check of v (Reader::number's range first).
bool passes(const KeyTrace::Key& k, double v) {
  if (std::abs(v) > kMaxMagnitude) return false;
  switch (k.check) {
    case KeyTrace::Check::Number: return true;
    case KeyTrace::Check::Positive: return v > 0.0;
    case KeyTrace::Check::Nonneg: return v >= 0.0;
    case KeyTrace::Check::Open: return v > k.lo && v < k.hi;
    case KeyTrace::Check::Closed: return !(v < k.lo || v > k.hi);
    case KeyTrace::Check::AtMost: return v <= k.hi;
  }
  return false;
}

// Stores v as the simple field reader stored it (the field at its offset in sc: the
// same member of another Scenario object).
void store(Scenario& sc, const KeyTrace::Key& k, double v) {
  char* at = reinterpret_cast<char*>(&sc) + k.offset;
  switch (k.field) {
    case KeyTrace::Field::Double: *reinterpret_cast<double*>(at) = v; break;
    case KeyTrace::Field::Optional: *reinterpret_cast<std::optional<double>*>(at) = v; break;
    case KeyTrace::Field::Schedule: {  // a constant (the key was a scalar): Reader::schedule's one point
      Schedule& s = *reinterpret_cast<Schedule*>(at);
      s.points.clear();
      s.points.push_back({0.0, v});
      break;
    }
  }
}

}  // namespace

void ParsedScenario::Impl::remember_checked(const std::vector<Override>& overrides, const KeyTrace& trace, const Scenario& sc,
                                            const YAML::Node& tree, const std::set<std::string>& created) const {
  // Not for: a plugin (its probe sees the whole scenario), a .tir tire (its fit, at the
  // static load), the same path twice or a path below another (which write wins).
  bool usable = !sc.tire.is_tir() && !(sc.tire_rear && sc.tire_rear->is_tir());
  for (const ControllerSpec* cs : {&sc.controller, &sc.controller_rear})
    usable = usable && cs->type != ControllerType::Plugin && cs->library.empty() && !cs->plugin;
  for (std::size_t i = 0; usable && i < overrides.size(); ++i)
    for (std::size_t j = 0; usable && j < overrides.size(); ++j)
      usable = i == j || (overrides[i].path != overrides[j].path && overrides[j].path.rfind(overrides[i].path + ".", 0) != 0);
  if (!usable) return;
  // Reset, then built anew: an assignment to the old reference would assign its
  // YAML::Node, and yaml-cpp's operator= makes the node it shares with a kept work
  // tree refer to the new tree (that list's next load would read the other list's).
  checked.reset();
  checked.emplace(Checked{overrides, trace.keys, trace.rule_sections, sc, tree, created});
}

bool ParsedScenario::known_valid(const std::vector<Override>& overrides) const { return impl_->patch(overrides, nullptr); }

// known_valid(); where it is true and no changed key is below `controller` (its
// section is copied into the rear axle's and has setters that write other fields),
// also the scenario a load gives (load() and check_load() give it: a sweep's runs
// after the first in a worker, docs/campaigns.md): the reference with the new numbers, the rules' one
// derived value (the quarter car's default wheel mass: recheck_rules), then what
// read_applied does after the keys, in its order: derive() (every value it writes is
// computed from keys, none from its own output: run again on the reference it gives
// the fresh values) and the quarter car's rear controller, a copy of the front's
// (load_plugins' last line; a car has a preset and is never a reference).
bool ParsedScenario::Impl::patch(const std::vector<Override>& overrides, std::optional<Scenario>* out) const {
  const Impl& m = *this;
  std::unique_lock<std::mutex> lock(m.work_mutex, std::try_to_lock);
  if (!lock.owns_lock() || !m.checked) return false;
  Impl::Checked& c = *m.checked;
  if (overrides.size() != c.applied.size()) return false;
  for (std::size_t i = 0; i < overrides.size(); ++i)
    if (overrides[i].path != c.applied[i].path) return false;
  std::vector<std::pair<std::size_t, double>> changed;
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    if (overrides[i].value == c.applied[i].value) continue;
    const KeyTrace::Key& k = c.keys[i];
    if (!checkable_alone(k, c.rule_sections)) return false;
    if (out && (k.path == "controller" || k.path.rfind("controller.", 0) == 0)) return false;
    const std::optional<double> v = parse_number(overrides[i].value);
    if (!v || !passes(k, *v)) return false;  // (the load gives the message)
    changed.emplace_back(i, *v);
  }
  if (!changed.empty()) {
    for (const auto& [i, v] : changed) store(c.sc, c.keys[i], v);
    try {
      const Reader r(m.file, overrides, c.created);
      recheck_rules(r, c.tree, c.sc);
    } catch (...) {
      m.checked.reset();  // (its numbers are changed)
      return false;
    }
    for (const auto& [i, v] : changed) c.applied[i].value = overrides[i].value;
  }
  if (out) {
    Scenario& sc = out->emplace(c.sc);
    derive(sc);
    if (!sc.car()) sc.controller_rear = sc.controller;
  }
  return true;
}

ParsedScenario::ParsedScenario(std::string text, std::string file) {
  auto impl = std::make_shared<Impl>();
  Impl& m = *impl;
  impl_ = impl;
  m.text = std::move(text);
  m.file = std::move(file);
  try {
    m.root = parse_root(m.text, m.file);
    const YAML::Node& root = *m.root;
    const YAML::Node e = root["expect"];
    if (e && e.IsMap())
      for (auto it = e.begin(); it != e.end(); ++it) {
        const YAML::Mark mk = it->first.Mark();
        m.expect_where.push_back(m.file + ":" + std::to_string(mk.line + 1) + ":" + std::to_string(mk.column + 1));
      }
    m.reusable = !has_preset_key(root);
  } catch (const ScenarioError&) {
    m.root.reset();
  }
}

Scenario ParsedScenario::load(const std::vector<Override>& overrides) const { return impl_->load(overrides, false); }
Scenario ParsedScenario::check_load(const std::vector<Override>& overrides) const { return impl_->load(overrides, true); }

Scenario ParsedScenario::Impl::load(const std::vector<Override>& overrides, bool remember) const {
  const Impl& m = *this;
  {
    std::optional<Scenario> sc;  // the last check's scenario with the new numbers (patch; it stays the reference)
    if (m.patch(overrides, &sc) && sc) return std::move(*sc);
  }
  bool fast = m.root.has_value();
  // (expect={}, a sweep's arm off, leaves no entry whose location could differ)
  for (const auto& o : overrides) fast = fast && (o.path != "expect" || o.value == "{}") && o.path.rfind("expect.", 0) != 0;
  if (fast) {
    try {
      if (std::optional<Scenario> sc = m.load_reusing(overrides, remember)) return std::move(*sc);
      return read_scenario(YAML::Clone(*m.root), m.file, overrides, &m.expect_where);
    } catch (...) {  // the message from the text
    }
  }
  return load_scenario_text(m.text, m.file, overrides);
}

const std::string& ParsedScenario::text() const { return impl_->text; }
const std::string& ParsedScenario::file() const { return impl_->file; }

}  // namespace tl
