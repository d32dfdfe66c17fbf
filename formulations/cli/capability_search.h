// The search behind `steplab capability` (docs/capability.md), without the
// simulator: a coarse sweep 0, step, 2·step, …, max, then per criterion a
// bisection inside the bracket between its largest passing force below every
// failure and its first failure. Recovery need not be monotone in the force:
// the result is stated about the forces tried, each of which gives a verdict
// under every criterion. Header-only (the steplab executable is built from
// main.cc and *_command.cc files); std only, so tests can use it alone.
#ifndef STEPLAB_CLI_CAPABILITY_SEARCH_H_
#define STEPLAB_CLI_CAPABILITY_SEARCH_H_

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace steplab::cli {

// The verdicts of summary.json's "criteria", in table order.
inline const std::vector<std::string>& CapabilityCriteria() {
  static const std::vector<std::string> names{"capture", "vrp_feasible", "reachable",
                                              "recovered_strict"};
  return names;
}

// Criterion name → passed, for one run.
using CriterionVerdicts = std::map<std::string, bool>;

// One force tried, with the verdict under every criterion.
struct CapabilityTrial {
  double force_n = 0;
  CriterionVerdicts passed;
  bool coarse = true;  // part of the coarse sweep (else a refinement probe)
};

// Runs the forces (in parallel if it likes); returns one verdict map per
// force, in order, each holding every criterion searched.
using CapabilityProbe =
    std::function<std::vector<CriterionVerdicts>(const std::vector<double>& forces_n)>;

struct CapabilitySearchParams {
  double max_force_n = 400;
  double coarse_step_n = 10;
  double resolution_n = 1;
  std::vector<std::string> criteria = CapabilityCriteria();
};

// What the forces tried say about one criterion.
struct CriterionCapability {
  // The largest tried force F such that every force tried ≤ F passed; none
  // when the smallest force tried (0 N) fails.
  std::optional<double> max_recoverable_force_n;
  std::optional<double> first_failure_n;          // smallest failing force tried
  bool bracketed = false;                         // some force tried failed
  bool monotone = true;                           // no force above first_failure_n passed
  std::vector<double> recovered_above_failure_n;  // those that did, ascending
};

struct CapabilitySearchResult {
  std::vector<CapabilityTrial> trials;  // in the order run
  std::map<std::string, CriterionCapability> criteria;
};

// 0, step, 2·step, … and max itself (once) when it is not on that grid.
inline std::vector<double> CoarseForces(double max_force_n, double coarse_step_n) {
  std::vector<double> forces;
  for (int k = 0;; ++k) {
    const double f = k * coarse_step_n;
    if (f > max_force_n - 1e-9 * coarse_step_n) break;
    forces.push_back(f);
  }
  forces.push_back(max_force_n);
  return forces;
}

inline bool Passed(const CapabilityTrial& t, const std::string& criterion) {
  const auto it = t.passed.find(criterion);
  if (it == t.passed.end())
    throw std::runtime_error("capability: the run at " + std::to_string(t.force_n) +
                             " N has no verdict for criterion " + criterion);
  return it->second;
}

inline CriterionCapability Summarize(const std::vector<CapabilityTrial>& trials,
                                     const std::string& criterion) {
  std::vector<const CapabilityTrial*> sorted;
  for (const auto& t : trials) sorted.push_back(&t);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto* a, const auto* b) { return a->force_n < b->force_n; });
  CriterionCapability c;
  for (const CapabilityTrial* t : sorted) {
    const bool ok = Passed(*t, criterion);
    if (!c.bracketed && ok) c.max_recoverable_force_n = t->force_n;
    if (!c.bracketed && !ok) {
      c.bracketed = true;
      c.first_failure_n = t->force_n;
    } else if (c.bracketed && ok && t->force_n > *c.first_failure_n) {
      c.monotone = false;
      c.recovered_above_failure_n.push_back(t->force_n);
    }
  }
  return c;
}

// The next force to probe for a criterion: the midpoint of its bracket,
// rounded to a multiple of the resolution; none when the bracket is resolved.
inline std::optional<double> RefinementForce(const CriterionCapability& c, double resolution_n) {
  if (!c.bracketed || !c.max_recoverable_force_n) return std::nullopt;
  const double lo = *c.max_recoverable_force_n, hi = *c.first_failure_n;
  if (hi - lo <= resolution_n * (1 + 1e-9)) return std::nullopt;
  const double mid = std::round(0.5 * (lo + hi) / resolution_n) * resolution_n;
  if (mid <= lo || mid >= hi) return std::nullopt;
  return mid;
}

inline void AddTrials(const std::vector<double>& forces, bool coarse, const CapabilityProbe& probe,
                      std::vector<CapabilityTrial>* trials) {
  const std::vector<CriterionVerdicts> verdicts = probe(forces);
  if (verdicts.size() != forces.size())
    throw std::runtime_error("capability: the probe returned a wrong number of verdicts");
  for (size_t i = 0; i < forces.size(); ++i) trials->push_back({forces[i], verdicts[i], coarse});
}

// The coarse sweep in one batch, then rounds of refinement: each round probes,
// in one batch, the midpoint of every unresolved criterion's bracket (brackets
// are recomputed from every force tried, whichever criterion asked for it).
inline CapabilitySearchResult SearchCapability(const CapabilitySearchParams& p,
                                               const CapabilityProbe& probe) {
  CapabilitySearchResult r;
  AddTrials(CoarseForces(p.max_force_n, p.coarse_step_n), true, probe, &r.trials);
  for (;;) {
    std::set<double> next;
    for (const auto& criterion : p.criteria)
      if (auto f = RefinementForce(Summarize(r.trials, criterion), p.resolution_n)) next.insert(*f);
    if (next.empty()) break;
    AddTrials({next.begin(), next.end()}, false, probe, &r.trials);
  }
  for (const auto& criterion : p.criteria) r.criteria[criterion] = Summarize(r.trials, criterion);
  return r;
}

// ---- ranking controllers by what their searches found ----

struct RankedCapability {
  std::string name;  // e.g. "dcm", "ismpc (anticipative)"
  CriterionCapability capability;
};

struct CapabilityRanking {
  std::vector<RankedCapability> order;  // most robust first
  // strictly_more[i]: order[i] passed every force tried up to one at which
  // order[i+1] had already failed (else the two brackets overlap: "≈").
  std::vector<bool> strictly_more;
};

// The limit lies in [lower, upper): every force tried up to lower passed, the
// one at upper failed (lower = −∞ when 0 N fails, upper = +∞ when none failed).
inline double LowerLimitN(const CriterionCapability& c) {
  return c.max_recoverable_force_n.value_or(-HUGE_VAL);
}
inline double UpperLimitN(const CriterionCapability& c) {
  return c.first_failure_n.value_or(HUGE_VAL);
}

inline CapabilityRanking RankByCapability(std::vector<RankedCapability> entries) {
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const double la = LowerLimitN(a.capability), lb = LowerLimitN(b.capability);
    if (la != lb) return la > lb;
    const double ua = UpperLimitN(a.capability), ub = UpperLimitN(b.capability);
    if (ua != ub) return ua > ub;
    return a.name < b.name;
  });
  CapabilityRanking r;
  for (size_t i = 0; i + 1 < entries.size(); ++i)
    r.strictly_more.push_back(LowerLimitN(entries[i].capability) >=
                              UpperLimitN(entries[i + 1].capability));
  r.order = std::move(entries);
  return r;
}

// The ranking as "a > b ≈ c", names in a run joined by "≈" sorted by name, so
// that two criteria that rank alike give the same text.
inline std::string RankingKey(const CapabilityRanking& r) {
  std::string key;
  std::vector<std::string> tied;
  auto flush = [&](const char* after) {
    std::sort(tied.begin(), tied.end());
    for (size_t k = 0; k < tied.size(); ++k) key += (k ? " ≈ " : "") + tied[k];
    key += after;
    tied.clear();
  };
  for (size_t i = 0; i < r.order.size(); ++i) {
    tied.push_back(r.order[i].name);
    if (i + 1 == r.order.size())
      flush("");
    else if (r.strictly_more[i])
      flush(" > ");
  }
  return key;
}

}  // namespace steplab::cli

#endif  // STEPLAB_CLI_CAPABILITY_SEARCH_H_
