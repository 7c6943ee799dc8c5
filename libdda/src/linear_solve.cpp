#include "dda/linear_solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "dda/errors.h"

namespace dda {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
long long pair_key(int i, int j) { return static_cast<long long>(i) << 32 | static_cast<unsigned>(j); }
}  // namespace

void build_system_pattern(const World& world, StepContext& ctx, SolverState& sys) {
  const Blocks& b = world.blocks();
  const int n = b.count();
  sys.dof_index.assign(n, {-1, -1, -1, -1, -1, -1});
  int next = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k)
      if (b.free_dofs[i] >> k & 1) sys.dof_index[i][k] = next++;
  sys.unknowns = next;
  // Block pairs: diagonal blocks plus each pair of blocks in contact (any state).
  sys.pair_slot.clear();
  std::vector<std::pair<int, int>> slots;
  sys.diagonal_slot.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    sys.diagonal_slot[i] = static_cast<int>(slots.size());
    slots.emplace_back(i, i);
  }
  for (ContactKinematics& k : ctx.kin) {
    const int lo = std::min(k.a, k.b), hi = std::max(k.a, k.b);
    auto [it, inserted] = sys.pair_slot.emplace(pair_key(lo, hi), static_cast<int>(slots.size()));
    if (inserted) slots.emplace_back(lo, hi);
    k.pair_slot = it->second;
  }
  // Column structure of the lower triangle.
  std::vector<std::vector<int>> rows(next);
  auto touch = [&](int i, int j) {
    for (int a = 0; a < 6; ++a) {
      const int gi = sys.dof_index[i][a];
      if (gi < 0) continue;
      for (int c = 0; c < 6; ++c) {
        const int gj = sys.dof_index[j][c];
        if (gj < 0) continue;
        if (gi >= gj) rows[gj].push_back(gi);
        else rows[gi].push_back(gj);
      }
    }
  };
  for (auto [i, j] : slots) touch(i, j);
  std::vector<int> outer(next + 1, 0), inner;
  for (int c = 0; c < next; ++c) {
    std::sort(rows[c].begin(), rows[c].end());
    rows[c].erase(std::unique(rows[c].begin(), rows[c].end()), rows[c].end());
    outer[c + 1] = outer[c] + static_cast<int>(rows[c].size());
  }
  inner.reserve(outer[next]);
  for (int c = 0; c < next; ++c) inner.insert(inner.end(), rows[c].begin(), rows[c].end());
  const bool same = sys.analysed && outer == sys.last_outer && inner == sys.last_inner;
  if (!same) {
    sys.K = SolverState::SparseMatrix(next, next);
    sys.K.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
    std::copy(outer.begin(), outer.end(), sys.K.outerIndexPtr());
    std::copy(inner.begin(), inner.end(), sys.K.innerIndexPtr());
    sys.last_outer = std::move(outer);
    sys.last_inner = std::move(inner);
    sys.analysed = false;
  }
  ctx.report.pattern_reused = same;
  // Entry lookups per slot.
  auto position = [&](int row, int col) {
    const int* begin = sys.K.innerIndexPtr() + sys.K.outerIndexPtr()[col];
    const int* end = sys.K.innerIndexPtr() + sys.K.outerIndexPtr()[col + 1];
    return static_cast<int>(std::lower_bound(begin, end, row) - sys.K.innerIndexPtr());
  };
  sys.slot_entries.assign(slots.size(), {});
  for (size_t s = 0; s < slots.size(); ++s) {
    auto [i, j] = slots[s];
    for (int a = 0; a < 6; ++a) {
      for (int c = 0; c < 6; ++c) {
        const int gi = sys.dof_index[i][a], gj = sys.dof_index[j][c];
        int pos = -1;
        if (gi >= 0 && gj >= 0 && (i != j || gi >= gj)) pos = position(std::max(gi, gj), std::min(gi, gj));
        sys.slot_entries[s][a * 6 + c] = pos;
      }
    }
  }
  sys.F.setZero(next);
}

void add_coupling(SolverState& sys, const StepContext& ctx, int slot, int i, int j, const Mat6& kij) {
  // The slot stores (lo, hi) block order; kij is given with rows of i and columns of j.
  const bool swapped = i > j;
  const std::array<int, 6>& di = sys.dof_index[i];
  const std::array<int, 6>& dj = sys.dof_index[j];
  const std::array<int, 36>& entry = sys.slot_entries[slot];
  double* values = sys.K.valuePtr();
  for (int a = 0; a < 6; ++a) {
    for (int c = 0; c < 6; ++c) {
      const double v = kij(a, c);
      if (v == 0) continue;
      const int gi = di[a], gj = dj[c];
      if (gi >= 0 && gj >= 0) {
        const int pos = swapped ? entry[c * 6 + a] : entry[a * 6 + c];
        if (pos >= 0) values[pos] += v;
      } else if (gi >= 0) {
        sys.F[gi] -= v * ctx.prescribed_d[j][c];
      } else if (gj >= 0 && i != j) {
        sys.F[gj] -= v * ctx.prescribed_d[i][a];
      }
    }
  }
}

void add_load(SolverState& sys, int i, const Vec6& f) {
  for (int a = 0; a < 6; ++a)
    if (sys.dof_index[i][a] >= 0) sys.F[sys.dof_index[i][a]] += f[a];
}

void load_block_terms(const World& world, const StepContext& ctx, SolverState& sys) {
  std::fill(sys.K.valuePtr(), sys.K.valuePtr() + sys.K.nonZeros(), 0.0);
  sys.F.setZero(sys.unknowns);
  for (int i = 0; i < world.blocks().count(); ++i) {
    add_coupling(sys, ctx, sys.diagonal_slot[i], i, i, ctx.block_k[i]);
    add_load(sys, i, ctx.block_f[i]);
  }
  sys.base_values.assign(sys.K.valuePtr(), sys.K.valuePtr() + sys.K.nonZeros());
  sys.base_rhs = sys.F;
}

double linear_solve(const World& world, StepContext& ctx, SolverState& sys) {
  const Blocks& b = world.blocks();
  ctx.d = ctx.prescribed_d;
  if (sys.unknowns == 0) return 0;
  auto t0 = Clock::now();
  if (!sys.analysed) {
    sys.ldlt.analyzePattern(sys.K);
    sys.analysed = true;
  }
  sys.ldlt.factorize(sys.K);
  // Locate a (near-)zero or negative pivot: K must be positive definite.
  const Eigen::VectorXd& piv = sys.ldlt.vectorD();
  const double dmax = piv.cwiseAbs().maxCoeff();
  int bad = -1;
  for (Eigen::Index k = 0; k < piv.size(); ++k) {
    if (!(piv[k] > 1e-15 * dmax)) {  // round-off level: nothing holds this unknown
      bad = static_cast<int>(k);
      break;
    }
  }
  if (sys.ldlt.info() != Eigen::Success || bad >= 0) {
    int dof = -1;
    if (bad >= 0) {
      const auto& p = sys.ldlt.permutationP().indices();
      for (Eigen::Index k = 0; k < p.size(); ++k)
        if (p[k] == bad) dof = static_cast<int>(k);
    }
    int block = -1, local = -1;
    for (int i = 0; i < b.count() && block < 0; ++i)
      for (int a = 0; a < 6; ++a)
        if (sys.dof_index[i][a] == dof) {
          block = i;
          local = a;
        }
    static const char* names[6] = {"u0", "v0", "r0", "eps_x", "eps_y", "gamma_xy"};
    std::ostringstream msg;
    msg << "singular system at step " << world.step_count();
    if (block >= 0)
      msg << ": block " << block << " is not restrained in " << names[local]
          << " (no closed contact, anchor or prescribed motion holds it"
          << (world.settings().mode == AnalysisMode::PureStatic
                  ? "; pure static mode has no inertia term to regularise it)"
                  : ")");
    throw SolverError(msg.str(), world.step_count(), block);
  }
  ctx.report.times.factorize += seconds_since(t0);
  t0 = Clock::now();
  const Eigen::VectorXd x = sys.ldlt.solve(sys.F);
  const Eigen::VectorXd r = sys.K.selfadjointView<Eigen::Lower>() * x - sys.F;
  const double fn = sys.F.norm();
  const double residual = fn > 0 ? r.norm() / fn : r.norm();
  for (int i = 0; i < b.count(); ++i)
    for (int a = 0; a < 6; ++a)
      if (sys.dof_index[i][a] >= 0) ctx.d[i][a] = x[sys.dof_index[i][a]];
  ctx.report.times.solve += seconds_since(t0);
  if (!x.allFinite()) {
    throw SolverError("non-finite displacement in the solve at step " + std::to_string(world.step_count()),
                      world.step_count());
  }
  return residual;
}

}  // namespace dda
