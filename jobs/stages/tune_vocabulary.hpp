#pragma once
// `motionvocab tune`: a search over derive parameters on labelled sessions, judged by
// leave-one-session-out cross-validation. Every setting is derived on every labelled
// session once (score[setting][session]); for each held-out session the setting with the
// best mean score on the other sessions is chosen, and its score on the held-out one is
// the honest estimate. The reported setting is the best on all sessions; its in-sample
// score is shown as such, never as the estimate.
//
// Score of a setting on a session: the mean of behavior frame NMI, behavior frame ARI and
// primitive purity minus chance purity (the three numbers method-notes reports).
// Settings: the config's own first; second, its label-free counterpart (the same config
// with derive.auto flipped, so a user sees on their own labels whether per-session selection
// beats fixed values); third, the same with the other derive.behavior_grouping (second pass
// or transition communities); then others drawn (seeded) from a grid around the config's own — each
// knob of derive_knobs() at its value and up to `steps` steps either side — until `budget`
// settings are tried. The draws are fixed before any score is seen, so every fold's choice
// among them is made without its held-out session.

#include <nlohmann/json.hpp>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "io/config/config.hpp"
#include "jobs/stages/vocabulary_scoring.hpp"

namespace mv::jobs {

struct TuneOptions {
  /// Settings tried, the config's own included; ≥ 1.
  int budget = 24;
  /// Half-width of each knob's grid, in steps (×/÷ the knob's factor, or ±1); ≥ 1.
  int steps = 2;
  std::uint64_t seed = 1;
};

struct TuneScore {
  double behavior_nmi = 0;
  double behavior_ari = 0;
  double primitive_purity_over_chance = 0;
  /// The mean of the three; NaN when the setting failed on the session (e.g. a graph that
  /// stays disconnected).
  double objective() const;
  bool failed = false;
};

struct TuneSetting {
  /// Knob key paths and values, in derive_knobs() order, then "derive.auto" and
  /// "derive.behavior_grouping.transitions" (0 or 1).
  std::vector<std::pair<std::string, double>> values;
  VocabularyOptions options;
};

struct TuneFold {
  std::string held_out;
  /// Index of the setting chosen on the other sessions, and its score on the held-out one.
  int chosen = 0;
  TuneScore held_out_score;
};

struct TuneResult {
  std::vector<std::string> sessions;
  std::vector<TuneSetting> settings;
  /// scores[setting][session]
  std::vector<std::vector<TuneScore>> scores;
  /// One per session; empty with a single labelled session (no held-out estimate). A
  /// setting that fails on its held-out session scores 0 there.
  std::vector<TuneFold> folds;
  /// The best mean objective over all sessions (ties: the earlier setting, so the
  /// config's own wins a tie).
  int chosen = 0;

  /// Mean and sample standard deviation of the held-out scores (NaN without folds).
  struct Summary {
    double mean = 0;
    double spread = 0;
  };
  Summary held_out(double (*of)(const TuneScore&)) const;
  /// Mean of a setting's scores over all sessions (default: the chosen one): in-sample,
  /// optimistic.
  double in_sample(double (*of)(const TuneScore&), int setting = -1) const;
};

/// Sessions of the archive (all, or those requested) that some label row covers.
std::vector<std::string> labelled_sessions(const io::ArchiveReader& archive, const io::LabelsFile& labels,
                                           const std::vector<std::string>& requested);

/// Tunes over `sessions` (each must have segments and labels). Throws std::invalid_argument
/// when a session has no labels or no segments.
TuneResult tune_vocabulary(const io::ArchiveReader& archive, const std::vector<std::string>& sessions,
                           const io::LabelsFile& labels, const io::Config& config, const TuneOptions& options);

nlohmann::json to_json(const TuneResult& result);

}  // namespace mv::jobs
