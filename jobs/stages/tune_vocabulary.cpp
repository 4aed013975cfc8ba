#include "jobs/stages/tune_vocabulary.hpp"

#include "engine/parallel/parallel_for.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>

#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/stage_stamp.hpp"

namespace mv::jobs {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The knob's grid: its value and up to `steps` steps either side (valid values only).
std::vector<double> grid_of(const DeriveKnob& knob, const VocabularyOptions& base, int steps) {
  const double value = knob.get(base);
  std::vector<double> grid;
  for (int step = -steps; step <= steps; ++step) {
    const double stepped = knob.integer ? value + step : value * std::pow(knob.factor, step);
    VocabularyOptions probe = base;
    knob.set(probe, stepped);
    if (probe.Validate().empty()) grid.push_back(stepped);
  }
  return grid;
}

std::vector<TuneSetting> draw_settings(const VocabularyOptions& base, const TuneOptions& options) {
  const std::vector<DeriveKnob>& knobs = derive_knobs();
  std::vector<std::vector<double>> grids;
  for (const DeriveKnob& knob : knobs) grids.push_back(grid_of(knob, base, options.steps));
  std::mt19937_64 rng(options.seed);
  std::vector<TuneSetting> settings;
  std::set<std::vector<double>> seen;
  // `values`: one per knob, then derive.auto and derive.behavior_grouping.transitions as 0 or 1.
  auto add = [&](const std::vector<double>& values) {
    if (!seen.insert(values).second) return;
    TuneSetting s;
    s.options = base;
    for (size_t k = 0; k < knobs.size(); ++k) {
      knobs[k].set(s.options, values[k]);
      s.values.emplace_back(knobs[k].key, values[k]);
    }
    const double automatic = values[knobs.size()], transitions = values[knobs.size() + 1];
    s.options.auto_select = automatic != 0;
    // 0 keeps the config's own grouping (second_pass when that is transitions).
    const BehaviorGrouping own_grouping = base.behavior_grouping == BehaviorGrouping::transitions
                                              ? BehaviorGrouping::second_pass
                                              : base.behavior_grouping;
    s.options.behavior_grouping = transitions != 0 ? BehaviorGrouping::transitions : own_grouping;
    s.values.emplace_back("derive.auto", automatic);
    s.values.emplace_back("derive.behavior_grouping.transitions", transitions);
    s.options.sampling.samples = 1;  // samples do not enter the scores
    settings.push_back(std::move(s));
  };
  const double own_auto = base.auto_select ? 1 : 0;
  const double own_transitions = base.behavior_grouping == BehaviorGrouping::transitions ? 1 : 0;
  std::vector<double> own;
  for (const DeriveKnob& knob : knobs) own.push_back(knob.get(base));
  own.push_back(own_auto);
  own.push_back(own_transitions);
  add(own);
  // The config's own with label-free selection flipped, then with the other behavior grouping.
  std::vector<double> flipped = own;
  flipped[knobs.size()] = 1 - own_auto;
  if (options.budget >= 2) add(flipped);
  flipped = own;
  flipped[knobs.size() + 1] = 1 - own_transitions;
  if (options.budget >= 3) add(flipped);
  // Draws until the budget is filled; the grid may hold fewer settings than the budget.
  double grid_size = 1;
  for (const auto& g : grids) grid_size *= static_cast<double>(g.size());
  const size_t wanted = static_cast<size_t>(std::min<double>(options.budget, grid_size + 2));
  for (int attempt = 0; settings.size() < wanted && attempt < 100 * options.budget; ++attempt) {
    std::vector<double> values;
    for (const auto& g : grids) values.push_back(g[std::uniform_int_distribution<size_t>(0, g.size() - 1)(rng)]);
    values.push_back(own_auto);
    values.push_back(own_transitions);
    add(values);
  }
  return settings;
}

TuneScore score_of(const VocabularyScore& s) {
  TuneScore t;
  t.behavior_nmi = s.behaviors.normalized_mutual_information;
  t.behavior_ari = s.behaviors.adjusted_rand_index;
  t.primitive_purity_over_chance = s.primitives.purity - s.primitives.chance_purity;
  return t;
}

/// Mean objective of a setting over the sessions other than `excluded` (−1: none excluded).
double mean_objective(const std::vector<TuneScore>& row, int excluded) {
  double sum = 0;
  int count = 0;
  for (size_t t = 0; t < row.size(); ++t) {
    if (static_cast<int>(t) == excluded) continue;
    if (row[t].failed) return -std::numeric_limits<double>::infinity();  // fails somewhere: never chosen
    sum += row[t].objective();
    ++count;
  }
  return count > 0 ? sum / count : kNaN;
}

int best_setting(const std::vector<std::vector<TuneScore>>& scores, int excluded) {
  int best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (size_t s = 0; s < scores.size(); ++s) {
    const double value = mean_objective(scores[s], excluded);
    if (value > best_value) {
      best_value = value;
      best = static_cast<int>(s);
    }
  }
  return best;
}

}  // namespace

std::vector<std::string> labelled_sessions(const io::ArchiveReader& archive, const io::LabelsFile& labels,
                                           const std::vector<std::string>& requested) {
  std::vector<std::string> out;
  for (const std::string& session : select_sessions(archive, requested)) {
    const io::SessionInfo info = archive.session(session);
    for (const auto& stream : info.streams) {
      if (!io::rows_for_stream(labels, session, stream.name, info.streams.size() == 1).empty()) {
        out.push_back(session);
        break;
      }
    }
  }
  return out;
}

double TuneScore::objective() const {
  if (failed) return kNaN;
  return (behavior_nmi + behavior_ari + primitive_purity_over_chance) / 3.0;
}

TuneResult::Summary TuneResult::held_out(double (*of)(const TuneScore&)) const {
  if (folds.empty()) return {kNaN, kNaN};
  double sum = 0;
  for (const TuneFold& f : folds) sum += of(f.held_out_score);
  const double mean = sum / static_cast<double>(folds.size());
  double squares = 0;
  for (const TuneFold& f : folds) squares += (of(f.held_out_score) - mean) * (of(f.held_out_score) - mean);
  const double spread = folds.size() > 1 ? std::sqrt(squares / static_cast<double>(folds.size() - 1)) : kNaN;
  return {mean, spread};
}

double TuneResult::in_sample(double (*of)(const TuneScore&), int setting) const {
  double sum = 0;
  for (const TuneScore& s : scores[static_cast<size_t>(setting < 0 ? chosen : setting)]) sum += of(s);
  return sum / static_cast<double>(sessions.size());
}

TuneResult tune_vocabulary(const io::ArchiveReader& archive, const std::vector<std::string>& sessions,
                           const io::LabelsFile& labels, const io::Config& config, const TuneOptions& options) {
  if (options.budget < 1)
    throw std::invalid_argument("tune: budget = " + std::to_string(options.budget) + "; violated: budget >= 1");
  if (options.steps < 1)
    throw std::invalid_argument("tune: steps = " + std::to_string(options.steps) + "; violated: steps >= 1");
  if (sessions.empty()) throw std::invalid_argument("tune: no labelled session to tune on");
  TuneResult result;
  result.sessions = sessions;
  std::vector<DeriveInput> inputs;
  std::vector<SessionTruth> truths;
  for (const std::string& session : sessions) {
    inputs.push_back(derive_input(archive, session));
    truths.push_back(session_truth(archive, session, labels, inputs.back().origin));
  }
  result.settings = draw_settings(config.derive, options);
  const size_t n_settings = result.settings.size(), n_sessions = sessions.size();
  result.scores.assign(n_settings, std::vector<TuneScore>(n_sessions));
  // Every (setting, session) derivation is independent and deterministic.
  mv::parallel_for(size_t{0}, n_settings * n_sessions, [&](size_t cell) {
    const size_t s = cell / n_sessions, t = cell % n_sessions;
    TuneScore& out = result.scores[s][t];
    try {
      const Vocabulary v = derive_vocabulary(inputs[t].segments, result.settings[s].options);
      out = score_of(score_vocabulary("st", v, inputs[t].origin, truths[t]));
    } catch (const std::runtime_error&) {
      out.failed = true;
    }
  });
  result.chosen = best_setting(result.scores, -1);
  if (n_sessions > 1) {
    for (size_t t = 0; t < n_sessions; ++t) {
      TuneFold fold;
      fold.held_out = sessions[t];
      fold.chosen = best_setting(result.scores, static_cast<int>(t));
      fold.held_out_score = result.scores[static_cast<size_t>(fold.chosen)][t];
      result.folds.push_back(fold);
    }
  }
  return result;
}

nlohmann::json to_json(const TuneResult& r) {
  auto score = [](const TuneScore& s) -> nlohmann::json {
    if (s.failed) return {{"failed", true}};
    return {{"behavior_nmi", s.behavior_nmi},
            {"behavior_ari", s.behavior_ari},
            {"primitive_purity_over_chance", s.primitive_purity_over_chance},
            {"objective", s.objective()}};
  };
  auto setting = [](const TuneSetting& s) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [key, value] : s.values) j[key] = value;
    return j;
  };
  nlohmann::json j{{"sessions", r.sessions}, {"settings", nlohmann::json::array()}, {"folds", nlohmann::json::array()}};
  for (size_t s = 0; s < r.settings.size(); ++s) {
    nlohmann::json row{{"parameters", setting(r.settings[s])}, {"scores", nlohmann::json::array()}};
    for (const TuneScore& t : r.scores[s]) row["scores"].push_back(score(t));
    j["settings"].push_back(row);
  }
  for (const TuneFold& f : r.folds) {
    j["folds"].push_back(
        {{"held_out", f.held_out}, {"chosen_setting", f.chosen}, {"held_out_score", score(f.held_out_score)}});
  }
  auto summary = [&](double (*of)(const TuneScore&)) -> nlohmann::json {
    const TuneResult::Summary h = r.held_out(of);
    nlohmann::json out{{"in_sample_mean", r.in_sample(of)}};
    if (!r.folds.empty()) {
      out["held_out_mean"] = h.mean;
      if (std::isfinite(h.spread)) out["held_out_spread"] = h.spread;
    }
    return out;
  };
  j["chosen_setting"] = r.chosen;
  j["chosen_parameters"] = setting(r.settings[static_cast<size_t>(r.chosen)]);
  j["behavior_nmi"] = summary([](const TuneScore& s) { return s.behavior_nmi; });
  j["behavior_ari"] = summary([](const TuneScore& s) { return s.behavior_ari; });
  j["primitive_purity_over_chance"] = summary([](const TuneScore& s) { return s.primitive_purity_over_chance; });
  j["held_out_estimate"] =
      r.folds.empty() ? "none: a single labelled session, no held-out estimate is possible" : "leave-one-session-out";
  return j;
}

}  // namespace mv::jobs
