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
  s.rotation = field<double>(p, "rotation", wp);
  f.stress = field<double>(p, "stress", wp);
  const auto& c = j["contacts"];
  const std::string wc = path + ": contacts";
  const auto a = field<int>(c, "a", wc), b = field<int>(c, "b", wc), state = field<int>(c, "state", wc);
  const auto fn = field<double>(c, "normal_force", wc), fs = field<double>(c, "shear_force", wc);
  const auto point = field<double>(c, "point", wc), normal = field<double>(c, "normal", wc);
  const size_t m = a.size();
  if (b.size() != m || state.size() != m || fn.size() != m || fs.size() != m || point.size() != 2 * m || normal.size() != 2 * m)
    throw std::invalid_argument(wc + ": arrays of different lengths");
  for (size_t k = 0; k < m; ++k) {
    Contact ct;
    ct.a = a[k];
    ct.b = b[k];
    ct.px = point[2 * k];
    ct.py = point[2 * k + 1];
    ct.nx = normal[2 * k];
    ct.ny = normal[2 * k + 1];
    ct.normal_force = fn[k];
    ct.shear_force = fs[k];
    ct.state = state[k];
    s.contacts.push_back(ct);
  }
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
