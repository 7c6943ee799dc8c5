// SPDX-License-Identifier: MIT
#include "dda/run_output.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dda/errors.h"

namespace dda {

namespace {
std::string errno_text(int e) { return std::strerror(e); }
}  // namespace

void write_all(int fd, const std::string& path, std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError("cannot write " + path + ": " + errno_text(n < 0 ? errno : EIO));
    text.remove_prefix(static_cast<size_t>(n));
  }
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError("cannot write " + path + " (creating " + tmp + "): " + errno_text(errno));
  // Every step is checked: on a full disk the data only fail at write or at fsync, and the
  // good file must stay until a complete replacement is on disk.
  try {
    write_all(fd, tmp, text);
  } catch (const InputError& e) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw InputError(std::string(e.what()) + " (" + path + " is left as it was)");
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throw InputError("cannot write " + path + ": syncing " + tmp + ": " + errno_text(e));
  }
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw InputError("cannot write " + path + ": closing " + tmp + ": " + errno_text(e));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw InputError("cannot write " + path + ": renaming " + tmp + " to it: " + errno_text(e));
  }
}

std::string history_csv_header() {
  return "step,segment,sigma1_Pa,sigma3_Pa,q_Pa,eps1,eps3,eps_v,width_m,height_m,porosity,contacts,open,"
         "sliding,locked,open_close_iterations,attempts,converged,max_penetration_m,penalty,sigma1_bottom_Pa,friction_solves,friction_settled,step_seconds\n";
}

std::string history_csv_row(const BiaxialSample& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%ld,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%d,%d,%d,%d,%d,%.6g,%.6g,%.9g,%d,%d,%.6g\n",
                s.step, s.segment, s.sigma1, s.sigma3, s.q, s.eps1, s.eps3, s.eps_v, s.width, s.height, s.porosity,
                s.contacts, s.open, s.sliding, s.locked, s.open_close_iterations, s.attempts, s.converged ? 1 : 0,
                s.max_penetration, s.penalty, s.sigma1_bottom, s.friction_solves, s.friction_settled ? 1 : 0, s.step_seconds);
  return buf;
}

std::string frame_json(const BiaxialTest& t, const BiaxialSample& s) {
  using nlohmann::json;
  const Blocks& b = t.world().blocks();
  const int n = t.particles();
  json j;
  j["step"] = s.step;
  j["eps1"] = s.eps1;
  j["q"] = s.q;
  j["sigma1"] = s.sigma1;
  j["sigma3"] = s.sigma3;
  auto extreme = [&](int block, int axis, bool largest) {
    double v = largest ? -1e300 : 1e300;
    for (int k = 0; k < b.vertex_count(block); ++k) {
      const double x = b.vertex(block, k)[axis];
      v = largest ? std::max(v, x) : std::min(v, x);
    }
    return v;
  };
  j["box"] = {extreme(t.left_plate(), 0, true), extreme(t.right_plate(), 0, false),
              extreme(t.bottom_plate(), 1, true), extreme(t.top_plate(), 1, false)};
  std::vector<int> vb(b.vertex_begin.begin(), b.vertex_begin.begin() + n + 1);
  std::vector<double> xy(b.xy.begin(), b.xy.begin() + 2 * vb.back());
  std::vector<double> centroid, rotation, stress;
  for (int i = 0; i < n; ++i) {
    centroid.push_back(b.centroid[i].x());
    centroid.push_back(b.centroid[i].y());
    rotation.push_back(b.rotation_rad[i]);
    for (int k = 0; k < 3; ++k) stress.push_back(b.stress[i][k]);
  }
  j["particles"] = {{"vertex_begin", vb}, {"xy", xy}, {"centroid", centroid}, {"rotation_rad", rotation}, {"stress", stress}};
  std::vector<int> ca, cb, state;
  std::vector<double> fn, fs, point, normal;
  auto plate_code = [&](int block) {
    if (block < n) return block;
    return -(block - n + 1);  // bottom -1, top -2, left -3, right -4
  };
  for (const Contact& c : t.world().contacts()) {
    // Store particle first, so a plate is always b; flip the normal (from b toward a) then.
    int a = c.a, bb = c.b;
    Vec2 nrm = c.normal;
    double shear = c.shear_force;
    if (a >= n) {
      std::swap(a, bb);
      nrm = -nrm;
      shear = c.shear_force;  // the force on the other block along the flipped tangent is the same
    }
    ca.push_back(plate_code(a));
    cb.push_back(plate_code(bb));
    state.push_back(static_cast<int>(c.state));
    fn.push_back(c.normal_force);
    fs.push_back(shear);
    point.push_back(c.point.x());
    point.push_back(c.point.y());
    normal.push_back(nrm.x());
    normal.push_back(nrm.y());
  }
  j["contacts"] = {{"a", ca}, {"b", cb}, {"state", state}, {"normal_force", fn}, {"shear_force", fs},
                   {"point", point}, {"normal", normal}};
  return j.dump();
}

}  // namespace dda
