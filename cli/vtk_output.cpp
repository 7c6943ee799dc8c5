// SPDX-License-Identifier: MIT
#include "vtk_output.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "dda/errors.h"
#include "dda/run_output.h"
#include "dda/scene_io.h"

namespace dda::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kVtkVertex = 1, kVtkPolygon = 7;  // VTK cell types

template <class T>
std::vector<T> array(const json& j, const char* name, const std::string& where) {
  if (!j.contains(name) || !j[name].is_array()) throw InputError(where + ": missing array \"" + name + "\"");
  return j[name].get<std::vector<T>>();
}

// An array under its name, or under the name frames written before the angles carried their
// unit gave it (rotation, angular_velocity), so that older run folders still convert.
template <class T>
std::vector<T> array_or_legacy(const json& j, const char* name, const char* legacy, const std::string& where) {
  return j.contains(name) || !j.contains(legacy) ? array<T>(j, name, where) : array<T>(j, legacy, where);
}

// One <DataArray> in ascii, numbers written to round trip.
template <class T>
void data_array(std::ostringstream& out, const char* type, const char* name, int components, const std::vector<T>& v) {
  out << "<DataArray type=\"" << type << "\"";
  if (name) out << " Name=\"" << name << "\"";
  if (components > 1) out << " NumberOfComponents=\"" << components << "\"";
  out << " format=\"ascii\">\n";
  char buf[32];
  for (size_t k = 0; k < v.size(); ++k) {
    if constexpr (std::is_floating_point_v<T>) std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(v[k]));
    else std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v[k]));
    out << buf << ((k + 1) % 12 == 0 || k + 1 == v.size() ? "\n" : " ");
  }
  out << "</DataArray>\n";
}

struct Grid {
  std::vector<double> points;  // x, y, z
  std::vector<long long> connectivity, offsets;
  std::vector<int> types;
  std::ostringstream cell_data;
};

std::string vtu_text(Grid& g) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << g.points.size() / 3
      << "\" NumberOfCells=\"" << g.types.size() << "\">\n<Points>\n";
  data_array(out, "Float64", nullptr, 3, g.points);
  out << "</Points>\n<Cells>\n";
  data_array(out, "Int64", "connectivity", 1, g.connectivity);
  data_array(out, "Int64", "offsets", 1, g.offsets);
  data_array(out, "UInt8", "types", 1, g.types);
  out << "</Cells>\n<CellData>\n" << g.cell_data.str() << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return out.str();
}

// The blocks `which` of a frame as polygon cells with their fields.
std::string blocks_vtu(const json& b, const std::vector<int>& which, const std::string& where) {
  const auto vb = array<long long>(b, "vertex_begin", where);
  const auto xy = array<double>(b, "xy", where), velocity = array<double>(b, "velocity", where);
  const auto angular = array_or_legacy<double>(b, "angular_velocity_rad_s", "angular_velocity", where);
  const auto rotation = array_or_legacy<double>(b, "rotation_rad", "rotation", where);
  const auto stress = array<double>(b, "stress", where);
  const auto model = array<int>(b, "model", where), material = array<int>(b, "material", where);
  const size_t n = model.size();
  if (vb.size() != n + 1 || velocity.size() != 2 * n || angular.size() != n || rotation.size() != n ||
      stress.size() != 3 * n || material.size() != n || vb.back() * 2 != static_cast<long long>(xy.size()))
    throw InputError(where + ": arrays of lengths that do not fit " + std::to_string(n) + " blocks");
  Grid g;
  std::vector<double> v3, w, r, tensor, mean;
  std::vector<int> id, m, mat;
  for (int i : which) {
    for (long long k = vb[i]; k < vb[i + 1]; ++k) {
      g.points.insert(g.points.end(), {xy[2 * k], xy[2 * k + 1], 0.0});
      g.connectivity.push_back(static_cast<long long>(g.points.size() / 3 - 1));
    }
    g.offsets.push_back(static_cast<long long>(g.connectivity.size()));
    g.types.push_back(kVtkPolygon);
    v3.insert(v3.end(), {velocity[2 * i], velocity[2 * i + 1], 0.0});
    w.push_back(angular[i]);
    r.push_back(rotation[i]);
    const double sx = stress[3 * i], sy = stress[3 * i + 1], txy = stress[3 * i + 2];
    tensor.insert(tensor.end(), {sx, txy, 0.0, txy, sy, 0.0, 0.0, 0.0, 0.0});
    mean.push_back(-0.5 * (sx + sy));
    id.push_back(i);
    m.push_back(model[i]);
    mat.push_back(material[i]);
  }
  data_array(g.cell_data, "Float64", "velocity", 3, v3);
  data_array(g.cell_data, "Float64", "angular_velocity_rad_s", 1, w);
  data_array(g.cell_data, "Float64", "rotation_rad", 1, r);
  data_array(g.cell_data, "Float64", "stress", 9, tensor);
  data_array(g.cell_data, "Float64", "mean_stress", 1, mean);
  data_array(g.cell_data, "Int32", "block", 1, id);
  data_array(g.cell_data, "Int32", "model", 1, m);
  data_array(g.cell_data, "Int32", "material", 1, mat);
  return vtu_text(g);
}

std::string contacts_vtu(const json& c, const std::string& where) {
  const auto a = array<int>(c, "a", where), b = array<int>(c, "b", where), state = array<int>(c, "state", where);
  const auto fn = array<double>(c, "normal_force", where), fs = array<double>(c, "shear_force", where);
  const auto point = array<double>(c, "point", where), normal = array<double>(c, "normal", where);
  const size_t m = a.size();
  if (b.size() != m || state.size() != m || fn.size() != m || fs.size() != m || point.size() != 2 * m ||
      normal.size() != 2 * m)
    throw InputError(where + ": arrays of different lengths");
  Grid g;
  std::vector<double> force, n3;
  for (size_t k = 0; k < m; ++k) {
    g.points.insert(g.points.end(), {point[2 * k], point[2 * k + 1], 0.0});
    g.connectivity.push_back(static_cast<long long>(k));
    g.offsets.push_back(static_cast<long long>(k + 1));
    g.types.push_back(kVtkVertex);
    const double nx = normal[2 * k], ny = normal[2 * k + 1];
    // The tangent is the normal turned a quarter counter-clockwise, (-ny, nx).
    force.insert(force.end(), {fn[k] * nx - fs[k] * ny, fn[k] * ny + fs[k] * nx, 0.0});
    n3.insert(n3.end(), {nx, ny, 0.0});
  }
  data_array(g.cell_data, "Float64", "force", 3, force);
  data_array(g.cell_data, "Float64", "normal", 3, n3);
  data_array(g.cell_data, "Float64", "normal_force", 1, fn);
  data_array(g.cell_data, "Float64", "shear_force", 1, fs);
  data_array(g.cell_data, "Int32", "state", 1, state);
  data_array(g.cell_data, "Int32", "a", 1, a);
  data_array(g.cell_data, "Int32", "b", 1, b);
  return vtu_text(g);
}

std::string vtu_name(const char* kind, long step) {
  char name[48];
  std::snprintf(name, sizeof name, "%s_%06ld.vtu", kind, step);
  return name;
}

}  // namespace

FrameVtu frame_vtu(const std::string& frame_text, const std::function<std::vector<int>()>& prescribed_fallback) {
  json j;
  try {
    j = json::parse(frame_text);
  } catch (const json::exception& e) {
    throw InputError(std::string("a frame that is not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("blocks") || !j.contains("contacts") || !j.contains("step") || !j.contains("time_s"))
    throw InputError("not a frame of dda run (it needs step, time_s, blocks and contacts; a biaxial run's frames: "
                     "python -m dda.biaxial --from-run RUN --vtk)");
  FrameVtu out;
  out.step = j["step"].get<long>();
  out.time = j["time_s"].get<double>();
  const std::string where = "frame " + std::to_string(out.step);
  const json& b = j["blocks"];
  const auto model = array<int>(b, "model", where + ": blocks");
  const std::vector<int> prescribed = b.contains("prescribed") ? array<int>(b, "prescribed", where + ": blocks")
                                      : prescribed_fallback    ? prescribed_fallback()
                                                               : std::vector<int>{};
  if (prescribed.size() != model.size())
    throw InputError(where + ": blocks.prescribed has " + std::to_string(prescribed.size()) + " flags for " +
                     std::to_string(model.size()) + " blocks");
  std::vector<int> free, fixed;
  for (size_t i = 0; i < model.size(); ++i) (model[i] == 2 || prescribed[i] != 0 ? fixed : free).push_back(static_cast<int>(i));
  out.blocks = blocks_vtu(b, free, where + ": blocks");
  out.fixed = blocks_vtu(b, fixed, where + ": blocks");
  out.contacts = contacts_vtu(j["contacts"], where + ": contacts");
  return out;
}

VtkSeries::VtkSeries(std::string folder, long resume_step) : folder_(std::move(folder)) {
  fs::create_directories(folder_);
  if (resume_step < 0) return;
  std::ifstream in(fs::path(folder_) / "blocks.pvd");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::regex entry(R"re(timestep="([^"]+)"[^>]*file="blocks_(\d+)\.vtu")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it) {
    const long step = std::stol((*it)[2]);
    if (step <= resume_step) entries_.emplace_back(step, std::stod((*it)[1]));
  }
}

void VtkSeries::add(const FrameVtu& f) {
  const fs::path dir(folder_);
  write_file_atomic((dir / vtu_name("blocks", f.step)).string(), f.blocks);
  write_file_atomic((dir / vtu_name("fixed", f.step)).string(), f.fixed);
  write_file_atomic((dir / vtu_name("contacts", f.step)).string(), f.contacts);
  if (entries_.empty() || entries_.back().first != f.step) entries_.emplace_back(f.step, f.time);
  for (const char* kind : {"blocks", "fixed", "contacts"}) {
    std::ostringstream pvd;
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "  <Collection>\n";
    char t[32];
    for (const auto& [step, time] : entries_) {
      std::snprintf(t, sizeof t, "%.17g", time);
      pvd << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << vtu_name(kind, step) << "\"/>\n";
    }
    pvd << "  </Collection>\n</VTKFile>\n";
    write_file_atomic((dir / (std::string(kind) + ".pvd")).string(), pvd.str());
  }
}

std::vector<long> export_scene_vtk(const std::string& run, const std::string& folder) {
  std::vector<fs::path> frames;
  const fs::path dir = fs::path(run) / "frames";
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("frame_", 0) == 0 && e.path().extension() == ".json") frames.push_back(e.path());
    }
  std::sort(frames.begin(), frames.end());  // zero-padded step numbers sort in step order
  if (frames.empty()) throw InputError(run + ": no frames/frame_*.json to export (is it a dda run folder?)");
  std::vector<int> prescribed;  // for frames without blocks.prescribed: the scene's, read once
  bool read = false;
  auto scene_prescribed = [&] {
    if (!read)
      for (const BlockSpec& b : load_scene((fs::path(run) / "scene.json").string()).blocks)
        prescribed.push_back(b.prescribed_dofs != 0);
    read = true;
    return prescribed;
  };
  VtkSeries series(folder.empty() ? (fs::path(run) / "vtk").string() : folder);
  std::vector<long> steps;
  for (const fs::path& p : frames) {
    std::ifstream in(p);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      series.add(frame_vtu(text, scene_prescribed));
    } catch (const InputError& e) {
      throw InputError(p.string() + ": " + e.what());
    }
    steps.push_back(series.entries().back().first);
  }
  return steps;
}

}  // namespace dda::cli
