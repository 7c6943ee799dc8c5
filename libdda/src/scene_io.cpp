// SPDX-License-Identifier: MIT
#include "dda/scene_io.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "dda/errors.h"
#include "dda/settings_table.h"

namespace dda {

using nlohmann::json;

namespace {

const char* kDofNames[6] = {"u0", "v0", "r0", "eps_x", "eps_y", "gamma_xy"};

std::string model_name(BlockModel m) {
  return m == BlockModel::Deformable ? "deformable" : m == BlockModel::Rigid ? "rigid" : "fixed";
}
std::string mode_name(AnalysisMode m) {
  return m == AnalysisMode::Dynamic ? "dynamic" : m == AnalysisMode::Static ? "static" : "pure_static";
}
std::string elastic_name(ElasticModel m) { return m == ElasticModel::PlaneStress ? "plane_stress" : "plane_strain"; }

json vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json a = json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) a.push_back(v[k]);
  return a;
}

json joint_json(const JointProperties& j) {
  return {{"friction_deg", j.friction_deg}, {"cohesion", j.cohesion}, {"tensile_strength", j.tensile_strength},
          {"contact_enabled", j.contact_enabled}};
}

// Nesting deeper than this is refused before parsing: a scene file nests 5 deep
// (scene.blocks[k].vertices[v][0]), and an unbounded depth costs stack in every recursive
// walk over the value (copy, dump, destruction).
constexpr int kMaxJsonDepth = 32;
// A bad value is quoted by at most this many characters.
constexpr size_t kExcerptChars = 80;

// The first characters of a value's JSON text, at most kExcerptChars, "..." when cut. Walks
// only as far as the excerpt needs, so a huge value costs no more than a small one.
void excerpt_into(const json& v, std::string& out, int depth) {
  if (out.size() > kExcerptChars) return;
  if (v.is_array() || v.is_object()) {
    if (depth > 4) {
      out += v.is_array() ? "[...]" : "{...}";
      return;
    }
    out += v.is_array() ? "[" : "{";
    bool first = true;
    for (auto it = v.begin(); it != v.end() && out.size() <= kExcerptChars; ++it) {
      if (!first) out += ", ";
      first = false;
      if (v.is_object()) out += json(it.key()).dump() + ": ";
      excerpt_into(it.value(), out, depth + 1);
    }
    out += v.is_array() ? "]" : "}";
  } else if (v.is_string()) {
    const std::string& str = v.get_ref<const std::string&>();
    out += json(str.substr(0, kExcerptChars + 1)).dump();
  } else {
    out += v.dump();
  }
}
std::string excerpt(const json& v) {
  std::string out;
  excerpt_into(v, out, 0);
  if (out.size() > kExcerptChars) out = out.substr(0, kExcerptChars - 3) + "...";
  return out;
}
std::string excerpt(const std::string& text) {
  return text.size() > kExcerptChars ? text.substr(0, kExcerptChars - 3) + "..." : text;
}

// Refuses text whose arrays and objects nest deeper than kMaxJsonDepth (brackets inside
// strings do not count). Linear in the text, no recursion.
void check_nesting(const std::string& text) {
  int depth = 0;
  bool in_string = false;
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (in_string) {
      if (c == '\\') ++k;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw InputError("scene file: arrays and objects nested deeper than " + std::to_string(kMaxJsonDepth) +
                         " levels at byte " + std::to_string(k) + " (a scene file nests 5 deep)");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// Reader with the path of the current field, for messages.
struct Reader {
  [[noreturn]] static void fail(const std::string& path, const json& v, const std::string& expected) {
    throw InputError("scene file: " + excerpt(path) + " = " + excerpt(v) + ": expected " + expected);
  }
  static void only(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) {
    if (!obj.is_object()) fail(path, obj, "an object");
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (auto it = obj.begin(); it != obj.end(); ++it)
      if (!ok.count(it.key())) fail(path + "." + it.key(), it.value(), "no such field (known: " + [&] {
        std::string s;
        for (const char* a : allowed) s += (s.empty() ? "" : ", ") + std::string(a);
        return s;
      }() + ")");
  }
  static double number(const json& v, const std::string& path) {
    if (!v.is_number()) fail(path, v, "a number");
    return v.get<double>();
  }
  // An integer in [lo, hi], checked before it is narrowed (so 2^32 is refused, not read as 0).
  static int integer(const json& v, const std::string& path, long long lo = 0,
                     long long hi = std::numeric_limits<int>::max()) {
    const std::string range = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    if (!v.is_number_integer()) fail(path, v, range);
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(hi)) fail(path, v, range);
      return static_cast<int>(u);
    }
    const auto x = v.get<std::int64_t>();
    if (x < lo || x > hi) fail(path, v, range);
    return static_cast<int>(x);
  }
  static bool boolean(const json& v, const std::string& path) {
    if (!v.is_boolean()) fail(path, v, "true or false");
    return v.get<bool>();
  }
  template <int N>
  static Eigen::Matrix<double, N, 1> vector(const json& v, const std::string& path) {
    if (!v.is_array() || v.size() != N) fail(path, v, "an array of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> out;
    for (int k = 0; k < N; ++k) out[k] = number(v[k], path + "[" + std::to_string(k) + "]");
    return out;
  }
};

// "schedule": [[t0, f0], [t1, f1], ...] (s, -), times increasing.
TimeTable read_schedule(const json& v, const std::string& path) {
  if (!v.is_array() || v.empty()) Reader::fail(path, v, "an array of [time (s), factor] pairs, at least one");
  TimeTable t;
  for (size_t k = 0; k < v.size(); ++k) {
    const std::string p = path + "[" + std::to_string(k) + "]";
    const Eigen::Vector2d point = Reader::vector<2>(v[k], p);
    if (!point.allFinite()) Reader::fail(p, v[k], "finite numbers");
    if (k > 0 && !(point[0] > t.time.back())) Reader::fail(p, v[k], "a time after the previous point's (times increase)");
    t.time.push_back(point[0]);
    t.factor.push_back(point[1]);
  }
  return t;
}

json schedule_json(const TimeTable& t) {
  json a = json::array();
  for (size_t k = 0; k < t.time.size(); ++k) a.push_back({t.time[k], t.factor[k]});
  return a;
}

// A Real, Integer or Boolean entry of the settings table (groups "settings" and "diagnostics")
// read into its field of `s`, its range checked; false for an entry with no number field.
bool read_table_number(const SettingInfo& f, const json& v, const std::string& path, Settings& s) {
  if (!setting_number(f, s)) return false;
  double value = 0;
  if (f.type == SettingType::Boolean) {
    value = Reader::boolean(v, path) ? 1 : 0;
  } else if (f.type == SettingType::Integer) {
    value = static_cast<double>(Reader::integer(v, path, static_cast<long long>(f.min), static_cast<long long>(f.max)));
  } else {
    value = Reader::number(v, path);
    if (!in_range(f, value)) Reader::fail(path, v, "a number in " + range_text(f) + " (" + f.unit + "): " + f.doc);
  }
  set_setting_number(f, s, value);
  return true;
}

// That entry's value as the scene file writes it (a bool, an integer or a number).
json table_number_json(const SettingInfo& f, const Settings& s) {
  const double v = *setting_number(f, s);
  if (f.type == SettingType::Boolean) return v != 0;
  if (f.type == SettingType::Integer) return static_cast<int>(v);
  return v;
}

// "settings": {"diagnostics": {...}}: every field of SolverDiagnostics, each optional.
SolverDiagnostics read_diagnostics(const json& j, const std::string& path, Settings s) {
  if (!j.is_object()) Reader::fail(path, j, "an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = path + "." + it.key();
    const SettingInfo* f = find_setting("diagnostics", it.key());
    if (!f) {
      std::string known;
      for (const SettingInfo& e : settings_table())
        if (e.group == "diagnostics") known += (known.empty() ? "" : ", ") + e.name;
      Reader::fail(p, it.value(), "no such field (known: " + known + ")");
    }
    if (read_table_number(*f, it.value(), p, s)) continue;
    // the one Choice of the group
    if (!it.value().is_string() || !parse_fill_ordering(it.value().get<std::string>(), s.diagnostics.fill_ordering))
      Reader::fail(p, it.value(), "one of " + range_text(*f));
  }
  return s.diagnostics;
}

json diagnostics_json(const Settings& s) {
  json d;
  for (const SettingInfo& f : settings_table())
    if (f.group == "diagnostics") d[f.name] = setting_number(f, s) ? table_number_json(f, s) : json(to_string(s.diagnostics.fill_ordering));
  return d;
}

void read_joint(const json& j, const std::string& path, JointProperties& out) {
  Reader::only(j, path, {"friction_deg", "cohesion", "tensile_strength", "contact_enabled"});
  if (j.contains("friction_deg")) out.friction_deg = Reader::number(j["friction_deg"], path + ".friction_deg");
  if (j.contains("cohesion")) out.cohesion = Reader::number(j["cohesion"], path + ".cohesion");
  if (j.contains("tensile_strength")) out.tensile_strength = Reader::number(j["tensile_strength"], path + ".tensile_strength");
  if (j.contains("contact_enabled")) out.contact_enabled = Reader::boolean(j["contact_enabled"], path + ".contact_enabled");
}

}  // namespace

std::string scene_to_json(const Scene& s) {
  json j;
  j["format"] = "libdda-scene";
  j["version"] = kSceneFormatVersion;
  j["materials"] = json::array();
  for (const Material& m : s.materials)
    j["materials"].push_back({{"name", m.name}, {"youngs_modulus", m.youngs_modulus}, {"poisson_ratio", m.poisson_ratio},
                              {"density", m.density}});
  j["default_joint"] = joint_json(s.default_joint);
  j["joints"] = json::array();
  for (const JointRule& r : s.joints)
    j["joints"].push_back({{"group_a", r.group_a}, {"group_b", r.group_b}, {"joint", joint_json(r.joint)}});
  j["blocks"] = json::array();
  for (const BlockSpec& b : s.blocks) {
    json v = json::array();
    for (const Vec2& p : b.vertices) v.push_back({p.x(), p.y()});
    json prescribed = json::array();
    for (int k = 0; k < 6; ++k)
      if (b.prescribed_dofs >> k & 1) prescribed.push_back(kDofNames[k]);
    j["blocks"].push_back({{"vertices", v}, {"material", b.material}, {"joint_group", b.joint_group},
                           {"model", model_name(b.model)}, {"prescribed", prescribed},
                           {"prescribed_rate", vec(b.prescribed_rate)}, {"initial_velocity", vec(b.initial_velocity)},
                           {"initial_stress", vec(b.initial_stress)}});
    if (!b.rate_schedule.empty()) j["blocks"].back()["rate_schedule"] = schedule_json(b.rate_schedule);
  }
  j["point_loads"] = json::array();
  for (const PointLoad& p : s.point_loads)
  {
    j["point_loads"].push_back({{"block", p.block}, {"point", vec(p.point)}, {"force", vec(p.force)}});
    if (!p.schedule.empty()) j["point_loads"].back()["schedule"] = schedule_json(p.schedule);
  }
  j["anchored_points"] = json::array();
  for (const AnchoredPoint& a : s.anchored_points)
  {
    j["anchored_points"].push_back({{"block", a.block}, {"point", vec(a.point)}, {"velocity", vec(a.velocity)}});
    if (!a.schedule.empty()) j["anchored_points"].back()["schedule"] = schedule_json(a.schedule);
  }
  json st;
  st["mode"] = mode_name(s.settings.mode);
  st["elastic"] = elastic_name(s.settings.elastic);
  st["gravity"] = vec(s.settings.gravity);
  st["linear_solver"] = to_string(s.settings.linear_solver);
  for (const SettingInfo& f : settings_table())
    if (f.group == "settings" && setting_number(f, s.settings)) st[f.name] = table_number_json(f, s.settings);
  if (!(s.settings.diagnostics == SolverDiagnostics{})) st["diagnostics"] = diagnostics_json(s.settings);
  j["settings"] = st;
  if (!s.run.empty()) {
    json r;
    if (s.run.steps > 0) r["steps"] = s.run.steps;
    if (s.run.time > 0) r["time"] = s.run.time;
    r["frame_every"] = s.run.frame_every;
    r["checkpoint_every"] = s.run.checkpoint_every;
    r["vtk"] = s.run.vtk;
    j["run"] = r;
  }
  return j.dump(1);
}

Scene scene_from_json(const std::string& text) {
  check_nesting(text);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number that overflows
    throw InputError(std::string("scene file: not valid JSON: ") + e.what());
  }
  Reader::only(j, "scene", {"format", "version", "materials", "default_joint", "joints", "blocks", "point_loads",
                            "anchored_points", "settings", "run"});
  if (!j.contains("format") || j["format"] != "libdda-scene")
    Reader::fail("format", j.contains("format") ? j["format"] : json(nullptr), "\"libdda-scene\"");
  if (!j.contains("version")) Reader::fail("version", json(nullptr), "an integer");
  const int version = Reader::integer(j["version"], "version");
  if (version != kSceneFormatVersion)
    Reader::fail("version", j["version"], "version " + std::to_string(kSceneFormatVersion) + " (this libdda reads no other)");
  Scene s;
  if (j.contains("materials")) {
    const json& ms = j["materials"];
    if (!ms.is_array()) Reader::fail("materials", ms, "an array");
    s.materials.clear();
    for (size_t k = 0; k < ms.size(); ++k) {
      const std::string p = "materials[" + std::to_string(k) + "]";
      Reader::only(ms[k], p, {"name", "youngs_modulus", "poisson_ratio", "density"});
      Material m;
      if (ms[k].contains("name")) {
        if (!ms[k]["name"].is_string()) Reader::fail(p + ".name", ms[k]["name"], "a string");
        m.name = ms[k]["name"].get<std::string>();
      }
      if (ms[k].contains("youngs_modulus")) m.youngs_modulus = Reader::number(ms[k]["youngs_modulus"], p + ".youngs_modulus");
      if (ms[k].contains("poisson_ratio")) m.poisson_ratio = Reader::number(ms[k]["poisson_ratio"], p + ".poisson_ratio");
      if (ms[k].contains("density")) m.density = Reader::number(ms[k]["density"], p + ".density");
      s.materials.push_back(m);
    }
  }
  if (j.contains("default_joint")) read_joint(j["default_joint"], "default_joint", s.default_joint);
  if (j.contains("joints")) {
    const json& js = j["joints"];
    if (!js.is_array()) Reader::fail("joints", js, "an array");
    for (size_t k = 0; k < js.size(); ++k) {
      const std::string p = "joints[" + std::to_string(k) + "]";
      Reader::only(js[k], p, {"group_a", "group_b", "joint"});
      JointRule r;
      if (!js[k].contains("group_a") || !js[k].contains("group_b")) Reader::fail(p, js[k], "group_a and group_b");
      r.group_a = Reader::integer(js[k]["group_a"], p + ".group_a");
      r.group_b = Reader::integer(js[k]["group_b"], p + ".group_b");
      if (js[k].contains("joint")) read_joint(js[k]["joint"], p + ".joint", r.joint);
      s.joints.push_back(r);
    }
  }
  if (!j.contains("blocks") || !j["blocks"].is_array())
    Reader::fail("blocks", j.contains("blocks") ? j["blocks"] : json(nullptr), "an array of blocks");
  const json& bs = j["blocks"];
  for (size_t k = 0; k < bs.size(); ++k) {
    const std::string p = "blocks[" + std::to_string(k) + "]";
    const json& b = bs[k];
    Reader::only(b, p, {"vertices", "material", "joint_group", "model", "prescribed", "prescribed_rate", "rate_schedule", "initial_velocity",
                        "initial_stress"});
    BlockSpec spec;
    if (!b.contains("vertices") || !b["vertices"].is_array())
      Reader::fail(p + ".vertices", b.contains("vertices") ? b["vertices"] : json(nullptr), "an array of [x, y] points");
    for (size_t v = 0; v < b["vertices"].size(); ++v)
      spec.vertices.push_back(Reader::vector<2>(b["vertices"][v], p + ".vertices[" + std::to_string(v) + "]"));
    if (b.contains("material")) spec.material = Reader::integer(b["material"], p + ".material");
    if (b.contains("joint_group")) spec.joint_group = Reader::integer(b["joint_group"], p + ".joint_group");
    if (b.contains("model")) {
      const json& m = b["model"];
      if (m == "deformable") spec.model = BlockModel::Deformable;
      else if (m == "rigid") spec.model = BlockModel::Rigid;
      else if (m == "fixed") spec.model = BlockModel::Fixed;
      else Reader::fail(p + ".model", m, "\"deformable\", \"rigid\" or \"fixed\"");
    }
    if (b.contains("prescribed")) {
      const json& pr = b["prescribed"];
      if (!pr.is_array()) Reader::fail(p + ".prescribed", pr, "an array of unknown names");
      for (size_t q = 0; q < pr.size(); ++q) {
        int found = -1;
        for (int d = 0; d < 6; ++d)
          if (pr[q] == kDofNames[d]) found = d;
        if (found < 0) Reader::fail(p + ".prescribed[" + std::to_string(q) + "]", pr[q], "one of u0, v0, r0, eps_x, eps_y, gamma_xy");
        spec.prescribed_dofs |= static_cast<std::uint8_t>(1 << found);
      }
    }
    if (b.contains("prescribed_rate")) spec.prescribed_rate = Reader::vector<6>(b["prescribed_rate"], p + ".prescribed_rate");
    if (b.contains("rate_schedule")) spec.rate_schedule = read_schedule(b["rate_schedule"], p + ".rate_schedule");
    if (b.contains("initial_velocity")) spec.initial_velocity = Reader::vector<6>(b["initial_velocity"], p + ".initial_velocity");
    if (b.contains("initial_stress")) spec.initial_stress = Reader::vector<3>(b["initial_stress"], p + ".initial_stress");
    s.blocks.push_back(spec);
  }
  if (j.contains("point_loads")) {
    const json& ls = j["point_loads"];
    if (!ls.is_array()) Reader::fail("point_loads", ls, "an array");
    for (size_t k = 0; k < ls.size(); ++k) {
      const std::string p = "point_loads[" + std::to_string(k) + "]";
      Reader::only(ls[k], p, {"block", "point", "force", "schedule"});
      PointLoad l;
      if (!ls[k].contains("block")) Reader::fail(p + ".block", json(nullptr), "a block index");
      l.block = Reader::integer(ls[k]["block"], p + ".block");
      if (ls[k].contains("point")) l.point = Reader::vector<2>(ls[k]["point"], p + ".point");
      if (ls[k].contains("force")) l.force = Reader::vector<2>(ls[k]["force"], p + ".force");
      if (ls[k].contains("schedule")) l.schedule = read_schedule(ls[k]["schedule"], p + ".schedule");
      s.point_loads.push_back(l);
    }
  }
  if (j.contains("anchored_points")) {
    const json& as = j["anchored_points"];
    if (!as.is_array()) Reader::fail("anchored_points", as, "an array");
    for (size_t k = 0; k < as.size(); ++k) {
      const std::string p = "anchored_points[" + std::to_string(k) + "]";
      Reader::only(as[k], p, {"block", "point", "velocity", "schedule"});
      AnchoredPoint a;
      if (!as[k].contains("block")) Reader::fail(p + ".block", json(nullptr), "a block index");
      a.block = Reader::integer(as[k]["block"], p + ".block");
      if (as[k].contains("point")) a.point = Reader::vector<2>(as[k]["point"], p + ".point");
      if (as[k].contains("velocity")) a.velocity = Reader::vector<2>(as[k]["velocity"], p + ".velocity");
      if (as[k].contains("schedule")) a.schedule = read_schedule(as[k]["schedule"], p + ".schedule");
      s.anchored_points.push_back(a);
    }
  }
  if (j.contains("run")) {
    const json& r = j["run"];
    Reader::only(r, "run", {"steps", "time", "frame_every", "checkpoint_every", "vtk"});
    if (r.contains("steps")) s.run.steps = Reader::integer(r["steps"], "run.steps", 1, 1000000000);
    if (r.contains("time")) {
      s.run.time = Reader::number(r["time"], "run.time");
      if (!(s.run.time > 0) || !std::isfinite(s.run.time)) Reader::fail("run.time", r["time"], "a finite time > 0 (s)");
    }
    if (r.contains("steps") && r.contains("time")) Reader::fail("run", r, "one of steps and time, not both");
    if (r.contains("frame_every"))
      s.run.frame_every = Reader::integer(r["frame_every"], "run.frame_every", 0, 1000000000);
    if (r.contains("checkpoint_every"))
      s.run.checkpoint_every = Reader::integer(r["checkpoint_every"], "run.checkpoint_every", 0, 1000000000);
    if (r.contains("vtk")) s.run.vtk = Reader::boolean(r["vtk"], "run.vtk");
  }
  if (j.contains("settings")) {
    const json& st = j["settings"];
    if (!st.is_object()) Reader::fail("settings", st, "an object");
    for (auto it = st.begin(); it != st.end(); ++it) {
      const std::string p = "settings." + it.key();
      const json& v = it.value();
      bool known = false;
      if (const SettingInfo* f = find_setting("settings", it.key())) known = read_table_number(*f, v, p, s.settings);
      if (it.key() == "mode") {
        known = true;
        if (v == "dynamic") s.settings.mode = AnalysisMode::Dynamic;
        else if (v == "static") s.settings.mode = AnalysisMode::Static;
        else if (v == "pure_static") s.settings.mode = AnalysisMode::PureStatic;
        else Reader::fail(p, v, "\"dynamic\", \"static\" or \"pure_static\"");
      } else if (it.key() == "elastic") {
        known = true;
        if (v == "plane_stress") s.settings.elastic = ElasticModel::PlaneStress;
        else if (v == "plane_strain") s.settings.elastic = ElasticModel::PlaneStrain;
        else Reader::fail(p, v, "\"plane_stress\" or \"plane_strain\"");
      } else if (it.key() == "linear_solver") {
        known = true;
        if (!v.is_string() || !parse_linear_solver(v.get<std::string>(), s.settings.linear_solver))
          Reader::fail(p, v, "\"auto\", \"ldlt\" or \"cholmod\"");
      } else if (it.key() == "gravity") {
        known = true;
        s.settings.gravity = Reader::vector<2>(v, p);
      } else if (it.key() == "diagnostics") {
        known = true;
        s.settings.diagnostics = read_diagnostics(v, p, s.settings);
      }
      if (!known && it.key() == "solver_threads") {
        // The former name of settings.threads: scene files and checkpoints written before the
        // rename still read, with the same meaning.
        if (st.contains("threads")) Reader::fail(p, v, "settings.threads alone (solver_threads is its former name)");
        known = read_table_number(*find_setting("settings", "threads"), v, "settings.threads", s.settings);
      }
      if (!known) Reader::fail(p, v, "no such setting");
    }
  }
  return s;
}

void save_scene(const Scene& scene, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write scene file " + path);
  out << scene_to_json(scene) << "\n";
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open scene file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return scene_from_json(ss.str());
}

}  // namespace dda
