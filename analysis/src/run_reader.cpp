// SPDX-License-Identifier: MIT
#include "dda/analysis/run_reader.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace dda::analysis {

namespace {
template <class T>
std::vector<T> field(const nlohmann::json& j, const char* name, const std::string& where) {
  if (!j.contains(name) || !j[name].is_array())
    throw std::invalid_argument(where + ": missing array \"" + name + "\"");
  return j[name].get<std::vector<T>>();
}

// The key of the cumulative rotations (rad): rotation_rad, or the legacy rotation that older
// run folders hold, so that they still load.
const char* rotation_key(const nlohmann::json& j) {
  return !j.contains("rotation_rad") && j.contains("rotation") ? "rotation" : "rotation_rad";
}

// A contact of a frame's arrays: block (or particle) indices a and b, the rest as written.
struct RawContacts {
  std::vector<int> a, b, state;
  std::vector<double> fn, fs, point, normal;
};

RawContacts read_contacts(const nlohmann::json& c, const std::string& wc) {
  RawContacts r{field<int>(c, "a", wc), field<int>(c, "b", wc), field<int>(c, "state", wc),
                field<double>(c, "normal_force", wc), field<double>(c, "shear_force", wc),
                field<double>(c, "point", wc), field<double>(c, "normal", wc)};
  const size_t m = r.a.size();
  if (r.b.size() != m || r.state.size() != m || r.fn.size() != m || r.fs.size() != m || r.point.size() != 2 * m ||
      r.normal.size() != 2 * m)
    throw std::invalid_argument(wc + ": arrays of different lengths");
  return r;
}

// Contact k with its two ends coded `a`, `b` (a a particle) and its normal times `sign`.
Contact contact(const RawContacts& r, size_t k, int a, int b, double sign) {
  Contact ct;
  ct.a = a;
  ct.b = b;
  ct.px = r.point[2 * k];
  ct.py = r.point[2 * k + 1];
  ct.nx = sign * r.normal[2 * k];
  ct.ny = sign * r.normal[2 * k + 1];
  ct.normal_force = r.fn[k];
  ct.shear_force = r.fs[k];
  ct.state = r.state[k];
  return ct;
}

// A frame of any scene (`dda run`): free blocks as particles, fixed and prescribed ones as walls.
Frame read_scene_frame(const nlohmann::json& j, const std::string& path) {
  Frame f;
  f.biaxial = false;
  for (const char* k : {"step", "time_s", "contacts"})
    if (!j.contains(k)) throw std::invalid_argument(path + ": missing field \"" + std::string(k) + "\"");
  f.step = j["step"].get<long>();
  f.time = j["time_s"].get<double>();
  const auto& p = j["blocks"];
  const std::string wp = path + ": blocks";
  const auto vb = field<int>(p, "vertex_begin", wp), model = field<int>(p, "model", wp);
  const auto xy = field<double>(p, "xy", wp), centroid = field<double>(p, "centroid", wp);
  const auto rotation_rad = field<double>(p, rotation_key(p), wp), stress = field<double>(p, "stress", wp);
  const auto prescribed = p.contains("prescribed") ? field<int>(p, "prescribed", wp) : std::vector<int>(model.size(), 0);
  const size_t n = model.size();
  if (vb.size() != n + 1 || centroid.size() != 2 * n || rotation_rad.size() != n || stress.size() != 3 * n ||
      prescribed.size() != n || vb.front() != 0 || static_cast<size_t>(vb.back()) * 2 != xy.size())
    throw std::invalid_argument(wp + ": arrays of lengths that do not fit " + std::to_string(n) + " blocks");
  std::vector<int> code(n);  // particle index, or wall code -(k + 1)
  Snapshot& s = f.snapshot;
  s.vertex_begin = {0};
  for (size_t i = 0; i < n; ++i) {
    if (model[i] == 2 || prescribed[i] != 0) {
      f.wall_block.push_back(static_cast<int>(i));
      code[i] = -static_cast<int>(f.wall_block.size());
      continue;
    }
    if (vb[i + 1] < vb[i]) throw std::invalid_argument(wp + ": vertex_begin decreases at block " + std::to_string(i));
    code[i] = static_cast<int>(f.particle_block.size());
    f.particle_block.push_back(static_cast<int>(i));
    s.xy.insert(s.xy.end(), xy.begin() + 2 * vb[i], xy.begin() + 2 * vb[i + 1]);
    s.vertex_begin.push_back(static_cast<int>(s.xy.size() / 2));
    s.centroid.insert(s.centroid.end(), {centroid[2 * i], centroid[2 * i + 1]});
    s.rotation_rad.push_back(rotation_rad[i]);
    f.stress.insert(f.stress.end(), stress.begin() + 3 * i, stress.begin() + 3 * i + 3);
  }
  if (f.particle_block.empty()) throw std::invalid_argument(wp + ": no free block (every block is fixed or prescribed)");
  s.wall_count = static_cast<int>(f.wall_block.size());
  Box& box = s.box;
  box = {s.xy[0], s.xy[0], s.xy[1], s.xy[1]};
  for (size_t k = 0; k + 1 < s.xy.size(); k += 2) {
    box.xmin = std::min(box.xmin, s.xy[k]), box.xmax = std::max(box.xmax, s.xy[k]);
    box.ymin = std::min(box.ymin, s.xy[k + 1]), box.ymax = std::max(box.ymax, s.xy[k + 1]);
  }
  const RawContacts r = read_contacts(j["contacts"], path + ": contacts");
  for (size_t k = 0; k < r.a.size(); ++k) {
    if (r.a[k] < 0 || r.b[k] < 0 || static_cast<size_t>(r.a[k]) >= n || static_cast<size_t>(r.b[k]) >= n)
      throw std::invalid_argument(path + ": contact " + std::to_string(k) + " names a block outside [0, " + std::to_string(n) + ")");
    const int a = code[r.a[k]], b = code[r.b[k]];
    if (a < 0 && b < 0) continue;  // between two walls: no particle's
    // The particle first, with the normal from b to a.
    s.contacts.push_back(a >= 0 ? contact(r, k, a, b, 1.0) : contact(r, k, b, a, -1.0));
  }
  validate(s);
  return f;
}
}  // namespace

Frame read_frame(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open frame " + path);
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
  if (j.is_object() && j.contains("blocks")) return read_scene_frame(j, path);
  Frame f;
  for (const char* k : {"step", "eps1", "q", "box", "particles", "contacts"})
    if (!j.contains(k)) throw std::invalid_argument(path + ": missing field \"" + std::string(k) + "\"");
  f.step = j["step"].get<long>();
  f.eps1 = j["eps1"].get<double>();
  f.q = j["q"].get<double>();
  f.sigma1 = j.value("sigma1", 0.0);
  f.sigma3 = j.value("sigma3", 0.0);
  const auto box = j["box"].get<std::vector<double>>();
  if (box.size() != 4) throw std::invalid_argument(path + ": \"box\" must have 4 numbers");
  Snapshot& s = f.snapshot;
  s.box = {box[0], box[1], box[2], box[3]};
  const auto& p = j["particles"];
  const std::string wp = path + ": particles";
  s.vertex_begin = field<int>(p, "vertex_begin", wp);
  s.xy = field<double>(p, "xy", wp);
  s.centroid = field<double>(p, "centroid", wp);
  s.rotation_rad = field<double>(p, rotation_key(p), wp);
  f.stress = field<double>(p, "stress", wp);
  const RawContacts r = read_contacts(j["contacts"], path + ": contacts");
  for (size_t k = 0; k < r.a.size(); ++k) s.contacts.push_back(contact(r, k, r.a[k], r.b[k], 1.0));
  validate(s);
  return f;
}

std::vector<std::string> list_frames(const std::string& run_dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  const fs::path dir = fs::path(run_dir) / "frames";
  if (!fs::is_directory(dir)) throw std::invalid_argument(run_dir + ": no frames/ folder");
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("frame_", 0) == 0 && e.path().extension() == ".json") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());  // zero-padded step numbers sort in step order
  return out;
}

const std::vector<double>& History::column(const std::string& name) const {
  for (size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return columns[k];
  throw std::invalid_argument("history has no column \"" + name + "\"");
}

History read_history(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open history " + path);
  History h;
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(path + ": empty");
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) h.names.push_back(name);
  h.columns.assign(h.names.size(), {});
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::stringstream ss(line);
    size_t k = 0;
    for (std::string cell; std::getline(ss, cell, ','); ++k) {
      if (k >= h.names.size()) throw std::invalid_argument(path + ": row " + std::to_string(row) + " has too many cells");
      try {
        h.columns[k].push_back(std::stod(cell));
      } catch (const std::exception&) {
        throw std::invalid_argument(path + ": row " + std::to_string(row) + ", column " + h.names[k] + ": not a number");
      }
    }
    if (k != h.names.size()) throw std::invalid_argument(path + ": row " + std::to_string(row) + " has " + std::to_string(k) + " cells");
  }
  return h;
}

}  // namespace dda::analysis
