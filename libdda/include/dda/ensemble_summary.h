// SPDX-License-Identifier: MIT
// The figures of an ensemble of runs: N copies of a scene, each with its own small seeded
// perturbation (specimen_perturbation.h), summarised quantity by quantity. A bifurcating
// specimen's single run is one branch; the comparison with the paper is the ensemble's.
#pragma once
#include <string>
#include <vector>

namespace dda {

// The statistics of one quantity over the members that define it (a null or missing value
// is left out, so `members` can be smaller than the ensemble).
struct EnsembleStatistic {
  std::string quantity;   // dotted path in summary.json, e.g. "first_peak.phi_deg"
  int members = 0;
  double mean = 0, std = 0;        // std: sample standard deviation (N - 1); 0 for one member
  double min = 0, max = 0;
  // Where 95 % of the members lie: the 2.5 % and 97.5 % quantiles of the members' values
  // (linear interpolation between order statistics, Hyndman & Fan type 7).
  double interval_low = 0, interval_high = 0;
  // The 95 % confidence interval of the mean, mean -+ t(0.975, N - 1) std / sqrt(N) (NaN below 2).
  double mean_low = 0, mean_high = 0;
};

// Every numeric leaf of the members' summary.json texts, in the order of the first member's
// file: statistics of each. Throws InputError naming the member (0-based) whose text is not JSON.
std::vector<EnsembleStatistic> ensemble_statistics(const std::vector<std::string>& member_summaries);

// ensemble.json: {"members": [names], "failed": [{"name", "reason"}], "statistics": {quantity:
// {members, mean, std, min, max, interval_95, mean_ci_95}}, "vs_paper": [{"quantity", "paper",
// "mean", "std", "min", "max", "interval_95", "paper_inside_interval"}]}. The vs_paper rows are
// those of the members' summaries (the same rows in each). names[k] names member_summaries[k].
struct FailedMember {
  std::string name, reason;
};
std::string ensemble_json(const std::vector<std::string>& names, const std::vector<std::string>& member_summaries,
                          const std::vector<FailedMember>& failed = {});

// members.csv: one row per member, one column per numeric quantity of ensemble_statistics
// (empty where a member lacks it), the first column the member's name.
std::string ensemble_members_csv(const std::vector<std::string>& names, const std::vector<std::string>& member_summaries);

}  // namespace dda
