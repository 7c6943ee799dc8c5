// SPDX-License-Identifier: MIT
#include "dda/ensemble_summary.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "dda/errors.h"

namespace dda {

namespace {

using nlohmann::json;

json parse_member(const std::string& text, size_t k) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError("ensemble member " + std::to_string(k) + ": summary is not JSON (" + std::string(e.what()).substr(0, 200) + ")");
  }
}

// Numeric leaves by dotted path ("peak.q_Pa", "loops.0.area_Pa"), in document order. The
// vs_paper table repeats other fields and is summarised row by row instead; booleans count as
// 0 / 1 (the share of members for which they hold).
void flatten(const json& j, const std::string& path, std::vector<std::pair<std::string, double>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (path.empty() && it.key() == "vs_paper") continue;
      flatten(it.value(), path.empty() ? it.key() : path + "." + it.key(), out);
    }
  } else if (j.is_array()) {
    for (size_t k = 0; k < j.size(); ++k) flatten(j[k], path + "." + std::to_string(k), out);
  } else if (j.is_boolean()) {
    out.emplace_back(path, j.get<bool>() ? 1.0 : 0.0);
  } else if (j.is_number()) {
    out.emplace_back(path, j.get<double>());
  }
}

// Student's t quantile t(0.975, dof): the table value up to 30 degrees of freedom, above it
// the Cornish-Fisher expansion about z = 1.959964 (Abramowitz & Stegun 26.7.5), within 1e-4
// of the exact value there and exact in the limit.
double t975(int dof) {
  static const double table[] = {12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
                                 2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
                                 2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof <= 30) return table[dof - 1];
  const double z = 1.959963985, z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z, n = dof;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
}

// Quantile p of sorted values, linear between order statistics (Hyndman & Fan type 7).
double quantile(const std::vector<double>& sorted, double p) {
  const double h = (sorted.size() - 1) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - lo) * (sorted[hi] - sorted[lo]);
}

EnsembleStatistic statistic(const std::string& quantity, std::vector<double> v) {
  EnsembleStatistic s;
  s.quantity = quantity;
  s.members = static_cast<int>(v.size());
  if (v.empty()) {
    s.mean = s.std = s.min = s.max = s.interval_low = s.interval_high = s.mean_low = s.mean_high = NAN;
    return s;
  }
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(ss / (v.size() - 1)) : 0;
  s.min = v.front();
  s.max = v.back();
  s.interval_low = quantile(v, 0.025);
  s.interval_high = quantile(v, 0.975);
  if (v.size() > 1) {
    const double half = t975(static_cast<int>(v.size()) - 1) * s.std / std::sqrt(static_cast<double>(v.size()));
    s.mean_low = s.mean - half;
    s.mean_high = s.mean + half;
  } else {
    s.mean_low = s.mean_high = NAN;
  }
  return s;
}

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json statistic_json(const EnsembleStatistic& s) {
  return {{"members", s.members}, {"mean", number(s.mean)}, {"std", number(s.std)}, {"min", number(s.min)},
          {"max", number(s.max)}, {"interval_95", {number(s.interval_low), number(s.interval_high)}},
          {"mean_ci_95", {number(s.mean_low), number(s.mean_high)}}};
}

}  // namespace

std::vector<EnsembleStatistic> ensemble_statistics(const std::vector<std::string>& members) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> values;
  for (size_t k = 0; k < members.size(); ++k) {
    std::vector<std::pair<std::string, double>> leaves;
    flatten(parse_member(members[k], k), "", leaves);
    for (const auto& [path, x] : leaves) {
      auto [it, added] = values.try_emplace(path);
      if (added) order.push_back(path);
      if (std::isfinite(x)) it->second.push_back(x);
    }
  }
  std::vector<EnsembleStatistic> out;
  for (const std::string& q : order) out.push_back(statistic(q, values[q]));
  return out;
}

std::string ensemble_json(const std::vector<std::string>& names, const std::vector<std::string>& members,
                          const std::vector<FailedMember>& failed) {
  if (names.size() != members.size())
    throw InputError("ensemble_json: " + std::to_string(names.size()) + " names for " + std::to_string(members.size()) + " members");
  json j;
  j["members"] = names;
  json f = json::array();
  for (const FailedMember& m : failed) f.push_back({{"name", m.name}, {"reason", m.reason}});
  j["failed"] = f;
  json stats = json::object();
  for (const EnsembleStatistic& s : ensemble_statistics(members)) stats[s.quantity] = statistic_json(s);
  j["statistics"] = stats;
  // The table against the paper, row by row of the members' own tables.
  std::vector<std::string> quantity;
  std::vector<double> paper;
  std::vector<std::vector<double>> model;
  for (size_t k = 0; k < members.size(); ++k) {
    const json m = parse_member(members[k], k);
    if (!m.contains("vs_paper")) continue;
    const json& rows = m["vs_paper"];
    for (size_t r = 0; r < rows.size(); ++r) {
      if (r == quantity.size()) {
        quantity.push_back(rows[r].value("quantity", ""));
        paper.push_back(rows[r].value("paper", NAN));
        model.emplace_back();
      }
      if (rows[r].value("quantity", "") != quantity[r])
        throw InputError("ensemble member " + std::to_string(k) + ": its vs_paper row " + std::to_string(r) + " is '" +
                         rows[r].value("quantity", "") + "', another member's is '" + quantity[r] + "'");
      if (rows[r]["model"].is_number()) model[r].push_back(rows[r]["model"].get<double>());
    }
  }
  json table = json::array();
  for (size_t r = 0; r < quantity.size(); ++r) {
    const EnsembleStatistic s = statistic(quantity[r], model[r]);
    json row = statistic_json(s);
    row["quantity"] = quantity[r];
    row["paper"] = paper[r];
    row["paper_inside_interval"] = s.members > 0 ? json(paper[r] >= s.interval_low && paper[r] <= s.interval_high) : json(nullptr);
    table.push_back(row);
  }
  j["vs_paper"] = table;
  return j.dump(2) + "\n";
}

std::string ensemble_members_csv(const std::vector<std::string>& names, const std::vector<std::string>& members) {
  if (names.size() != members.size())
    throw InputError("ensemble_members_csv: " + std::to_string(names.size()) + " names for " + std::to_string(members.size()) + " members");
  const std::vector<EnsembleStatistic> stats = ensemble_statistics(members);
  std::string csv = "member";
  for (const EnsembleStatistic& s : stats) csv += "," + s.quantity;
  csv += "\n";
  for (size_t k = 0; k < members.size(); ++k) {
    std::vector<std::pair<std::string, double>> leaves;
    flatten(parse_member(members[k], k), "", leaves);
    std::map<std::string, double> v(leaves.begin(), leaves.end());
    csv += names[k];
    for (const EnsembleStatistic& s : stats) {
      csv += ",";
      const auto it = v.find(s.quantity);
      if (it != v.end() && std::isfinite(it->second)) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.10g", it->second);
        csv += buf;
      }
    }
    csv += "\n";
  }
  return csv;
}

}  // namespace dda
