#include "engine/synth/synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "engine/numeric/random.hpp"
#include "engine/segment/spline.hpp"
#include "engine/skeleton/euler_angles.hpp"

namespace mv {

std::string SynthesisOptions::Validate() const {
  if (std::string why = hop.Validate(); !why.empty()) return "hop." + why;
  std::ostringstream why;
  if (frames < 1)
    why << "frames = " << frames << "; violated: frames >= 1";
  else if (frames_each < 0)
    why << "frames_each = " << frames_each << "; violated: frames_each >= 0";
  else if (!(fps > 0) || !std::isfinite(fps))
    why << "fps = " << fps << "; violated: fps > 0";
  else if (blend_frames < 0)
    why << "blend_frames = " << blend_frames << "; violated: blend_frames >= 0";
  else if (start_primitive < -1)
    why << "start_primitive = " << start_primitive << "; violated: start_primitive >= -1";
  for (int b : behaviors) {
    if (b < 0 && why.str().empty()) why << "behaviors holds " << b << "; violated: behavior >= 0";
  }
  return why.str();
}

std::string to_string(SynthesisStop stop) {
  return stop == SynthesisStop::reached_length ? "reached_length" : "no_candidates";
}

std::string to_string(PieceReason reason) {
  switch (reason) {
    case PieceReason::start:
      return "start";
    case PieceReason::transition:
      return "transition";
    case PieceReason::loop:
      return "loop";
    case PieceReason::within_behavior:
      return "within_behavior";
    case PieceReason::linked_behavior:
      return "linked_behavior";
    case PieceReason::nearest:
      return "nearest";
    case PieceReason::next_behavior:
      return "next_behavior";
    case PieceReason::cut_back:
      return "cut_back";
    case PieceReason::enter_exemplar:
      return "enter_exemplar";
  }
  return "start";
}

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

bool contains(const std::vector<int>& sorted, int x) { return std::binary_search(sorted.begin(), sorted.end(), x); }

// Moves every column of `frames` by the whole turns that bring its first row within 180
// degrees of `last`, so that a piece continues the angles it is appended to.
void continue_turns(const Eigen::RowVectorXd& last, Eigen::MatrixXd& frames,
                    const std::vector<std::uint8_t>* is_angle) {
  for (Eigen::Index c = 0; c < frames.cols(); ++c) {
    if (is_angle != nullptr && !(*is_angle)[static_cast<std::size_t>(c)]) continue;
    const double offset = last[c] - frames(0, c);
    frames.col(c).array() += offset - wrapped_degrees(offset);
  }
}

// `normalized` (normalized_frames × columns) resampled to the piece's duration at fps.
Eigen::MatrixXd in_output_time(const Eigen::MatrixXd& normalized, double duration_s, double fps) {
  const int frames = std::max(2, static_cast<int>(std::lround(duration_s * fps)) + 1);
  const NotAKnotSpline spline(Eigen::VectorXd::LinSpaced(normalized.rows(), 0.0, 1.0), normalized);
  return spline.evaluate(Eigen::VectorXd::LinSpaced(frames, 0.0, 1.0));
}

// A frame-major row of `columns` values per frame as a frames × columns matrix.
Eigen::MatrixXd frames_of(const Eigen::RowVectorXd& row, Eigen::Index columns) {
  return Eigen::Map<const RowMajor>(row.data(), row.size() / columns, columns);
}

// Rows of `per_segment` (frame-major, `columns` values per frame) mixed by one sample's
// Shepard weights over the module's exemplars, as a normalized_frames × columns matrix.
Eigen::MatrixXd mixed(const PrimitiveModule& module, int sample, const SynthesisBody::Rows& per_segment, int columns) {
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(per_segment.cols());
  for (Eigen::Index e = 0; e < module.sample_weights.cols(); ++e) {
    const double w = module.sample_weights(sample, e);
    if (w != 0.0) sum += w * per_segment.row(module.exemplars[static_cast<std::size_t>(e)]).cast<double>();
  }
  return frames_of(sum, columns);
}

// The least of an exemplar entered mid-way, or of a piece cut short, that is played:
// shorter pieces make a stream of fragments.
constexpr double kShortestEntry_s = 0.2;

struct Candidate {
  int behavior;
  int primitive;
  int sample;
  double weight;
  double hop;
  /// Normalised frame where the piece begins (0 = its start; later only for exemplars).
  int entry = 0;
};

// Candidates collected with those of `preferred` primitives kept apart: take() gives only
// those (as of `preferred_behavior`) when there are any, else all.
struct Preferring {
  const std::vector<int>& preferred;
  int preferred_behavior;
  std::vector<Candidate> any, mine;

  void add(Candidate c) {
    any.push_back(c);
    if (!std::binary_search(preferred.begin(), preferred.end(), c.primitive)) return;
    c.behavior = preferred_behavior;
    mine.push_back(c);
  }
  std::vector<Candidate> take() { return mine.empty() ? std::move(any) : std::move(mine); }
};

struct Piece {
  Eigen::MatrixXd dofs;
  Eigen::MatrixXd body;
};

class Synthesizer {
 public:
  Synthesizer(const Vocabulary& vocabulary, int normalized_frames, const SynthesisOptions& options,
              const SynthesisBody* body)
      : v_(vocabulary),
        normalized_frames_(normalized_frames),
        options_(options),
        body_(body),
        starts_(vocabulary.primitives.size()),
        ends_(vocabulary.primitives.size()) {
    const Eigen::Index values = vocabulary.primitives.front().exemplar_vectors.cols();
    dofs_ = values / normalized_frames;
  }

  // Choices of a primitive: its interpolated samples, then (unless strict) its exemplars
  // themselves — real motion, whose ends meet the starts of the segments that followed them.
  int choices(int primitive) const {
    const PrimitiveModule& module = v_.primitives[static_cast<std::size_t>(primitive)];
    return module.sample_count() + (options_.strict ? 0 : static_cast<int>(module.exemplars.size()));
  }

  // The piece of (primitive, choice) from normalised frame `entry` on, in output time, DOFs
  // and (when given) body.
  Piece piece(int primitive, int choice, int entry) const {
    const PrimitiveModule& module = v_.primitives[static_cast<std::size_t>(primitive)];
    const bool exemplar = choice >= module.sample_count();
    const int e = choice - module.sample_count();
    double duration = 0.0;
    if (!exemplar && module.sample_durations_s.size() > choice) duration = module.sample_durations_s[choice];
    if (exemplar && module.exemplar_durations_s.size() > e) duration = module.exemplar_durations_s[e];
    duration *= static_cast<double>(normalized_frames_ - 1 - entry) / (normalized_frames_ - 1);
    const Eigen::RowVectorXd trajectory = exemplar
                                              ? Eigen::RowVectorXd(module.exemplar_vectors.row(e).cast<double>())
                                              : Eigen::RowVectorXd(sample_trajectory(module, choice).cast<double>());
    Piece out;
    out.dofs =
        in_output_time(frames_of(trajectory, dofs_).bottomRows(normalized_frames_ - entry), duration, options_.fps);
    if (body_ != nullptr) {
      const int values = body_->layout.values();
      const Eigen::MatrixXd curves =
          exemplar
              ? frames_of(body_->segments.row(module.exemplars[static_cast<std::size_t>(e)]).cast<double>(), values)
              : mixed(module, choice, body_->segments, values);
      out.body = in_output_time(curves.bottomRows(normalized_frames_ - entry), duration, options_.fps);
    }
    return out;
  }

  // Exemplars entered mid-way: every (primitive, exemplar, normalised frame from 1 on that
  // leaves at least kShortestEntry_s of it to play) whose posture lies within the hop threshold of
  // `posture`, those of `preferred` only when it has some.
  std::vector<Candidate> entries(const Eigen::RowVectorXd& posture, const std::vector<int>& primitives,
                                 const std::vector<int>& preferred, int preferred_behavior) const {
    Preferring found{preferred, preferred_behavior, {}, {}};
    for (int p : primitives) {
      const PrimitiveModule& module = v_.primitives[static_cast<std::size_t>(p)];
      for (Eigen::Index e = 0; e < module.exemplar_vectors.rows(); ++e) {
        const double duration = module.exemplar_durations_s.size() > e ? module.exemplar_durations_s[e] : 0.0;
        const double frame_s = duration / (normalized_frames_ - 1);
        for (int k = 1; k + 2 <= normalized_frames_ && (normalized_frames_ - 1 - k) * frame_s >= kShortestEntry_s;
             ++k) {
          const auto frame = module.exemplar_vectors.row(e).segment(static_cast<Eigen::Index>(k) * dofs_, dofs_);
          const double hop = posture_hop(posture, frame, options_.hop.threshold_deg);
          if (hop > options_.hop.threshold_deg) continue;
          found.add({-1, p, module.sample_count() + static_cast<int>(e), 1.0, hop, k});
        }
      }
    }
    return found.take();
  }

  // Candidates among `primitives` whose samples start within the hop threshold of the end
  // of (current, sample); `weight` gives each primitive's weight (<= 0 leaves it out).
  template <class Weight>
  std::vector<Candidate> within_hop(int current, int sample, const std::vector<int>& primitives, int behavior,
                                    Weight weight) {
    std::vector<Candidate> out;
    const auto& end = ends(current);
    for (int next : primitives) {
      const double w = weight(next);
      if (w <= 0.0) continue;
      const auto& start = starts(next);
      for (Eigen::Index s = 0; s < start.rows(); ++s) {
        const double hop = posture_hop(end.row(sample), start.row(s), options_.hop.threshold_deg);
        if (hop <= options_.hop.threshold_deg) out.push_back({behavior, next, static_cast<int>(s), w, hop});
      }
    }
    return out;
  }

  // The sample of `primitives` that starts nearest the end of (current, sample).
  std::optional<Candidate> nearest(int current, int sample, const std::vector<int>& primitives, int behavior) {
    std::optional<Candidate> best;
    const auto& end = ends(current);
    for (int next : primitives) {
      const auto& start = starts(next);
      for (Eigen::Index s = 0; s < start.rows(); ++s) {
        const double hop = posture_hop(end.row(sample), start.row(s));
        if (!best || hop < best->hop) best = Candidate{behavior, next, static_cast<int>(s), 1.0, hop};
      }
    }
    return best;
  }

  // The latest row t in [first, last] of `posture_frames` where some choice of `primitives`
  // starts within the hop threshold, with those choices (only those of `preferred` when it
  // has some there), else some exemplar frame lies within it (entries); t = -1 when there is
  // none.
  std::pair<int, std::vector<Candidate>> latest_exit(const Eigen::MatrixXd& posture_frames, int first, int last,
                                                     const std::vector<int>& primitives,
                                                     const std::vector<int>& preferred, int preferred_behavior) {
    for (int t = last; t >= first; --t) {
      Preferring found{preferred, preferred_behavior, {}, {}};
      for (int next : primitives) {
        const auto& start = starts(next);
        for (Eigen::Index s = 0; s < start.rows(); ++s) {
          const double hop = posture_hop(posture_frames.row(t), start.row(s), options_.hop.threshold_deg);
          if (hop <= options_.hop.threshold_deg) found.add({-1, next, static_cast<int>(s), 1.0, hop});
        }
      }
      if (std::vector<Candidate> near = found.take(); !near.empty()) return {t, near};
      std::vector<Candidate> entered = entries(posture_frames.row(t), primitives, preferred, preferred_behavior);
      if (!entered.empty()) return {t, entered};
    }
    return {-1, {}};
  }

 private:
  const RowMajor& starts(int p) { return postures(p, starts_, 0); }
  const RowMajor& ends(int p) { return postures(p, ends_, (normalized_frames_ - 1) * dofs_); }

  // Seam postures of a primitive's choices, made once per call when first needed: each step
  // then compares one end posture with start postures instead of unpacking whole samples.
  const RowMajor& postures(int p, std::vector<std::optional<RowMajor>>& cache, Eigen::Index first) {
    auto& slot = cache[static_cast<std::size_t>(p)];
    if (!slot) {
      const PrimitiveModule& module = v_.primitives[static_cast<std::size_t>(p)];
      RowMajor rows(choices(p), dofs_);
      rows.topRows(module.sample_count()) = sample_values(module, first, dofs_).cast<double>();
      rows.bottomRows(rows.rows() - module.sample_count()) =
          module.exemplar_vectors.middleCols(first, dofs_).cast<double>().topRows(rows.rows() - module.sample_count());
      slot = std::move(rows);
    }
    return *slot;
  }

  const Vocabulary& v_;
  int normalized_frames_;
  const SynthesisOptions& options_;
  const SynthesisBody* body_;
  Eigen::Index dofs_ = 0;
  std::vector<std::optional<RowMajor>> starts_, ends_;
};

// Draw by cumulative weight (ordered, so the draw is the same on every platform).
const Candidate& draw(const std::vector<Candidate>& candidates, std::mt19937_64& rng) {
  double total = 0.0;
  for (const Candidate& c : candidates) total += c.weight;
  const double target = uniform01(rng) * total;
  double cumulative = 0.0;
  for (const Candidate& c : candidates) {
    cumulative += c.weight;
    if (target < cumulative) return c;
  }
  return candidates.back();
}

// Behaviors other than `b` whose components exchange an observed transition with b's.
std::vector<int> linked_behaviors(const Vocabulary& v, int b) {
  std::vector<int> out;
  const std::vector<int>& mine = v.behaviors[static_cast<std::size_t>(b)].components;
  for (int other = 0; other < static_cast<int>(v.behaviors.size()); ++other) {
    if (other == b) continue;
    const std::vector<int>& theirs = v.behaviors[static_cast<std::size_t>(other)].components;
    const bool linked = std::any_of(mine.begin(), mine.end(), [&](int x) {
      return std::any_of(theirs.begin(), theirs.end(),
                         [&](int y) { return v.transition_counts(x, y) > 0 || v.transition_counts(y, x) > 0; });
    });
    if (linked) out.push_back(other);
  }
  return out;
}

// Appends `next` after `previous`: the seam posture (the piece's first frame) is dropped;
// angles move by whole turns and quaternions take the previous signs so the curves continue;
// with blending, the remaining offset fades out over the first frames.
void join(const Piece& previous, Piece& next, const SynthesisBody* body, int blend_frames) {
  if (body != nullptr) {
    const BodyLayout& layout = body->layout;
    const Eigen::RowVectorXd last = previous.body.bottomRows(1);
    Eigen::MatrixXd channels = next.body.leftCols(static_cast<Eigen::Index>(layout.channels.size()));
    continue_turns(last.head(channels.cols()), channels, &layout.is_angle);
    next.body.leftCols(channels.cols()) = channels;
    for (int q : layout.quaternions()) {
      if (last.segment(q, 4).dot(next.body.row(0).segment(q, 4)) < 0.0) next.body.middleCols(q, 4) *= -1.0;
    }
  }
  continue_turns(previous.dofs.bottomRows(1), next.dofs, nullptr);
  const auto blend = [&](const Eigen::MatrixXd& before, Eigen::MatrixXd& after) {
    const Eigen::RowVectorXd offset = before.bottomRows(1) - after.topRows(1);
    Eigen::MatrixXd appended = after.bottomRows(after.rows() - 1);
    const int n = std::min<int>(blend_frames, static_cast<int>(appended.rows()));
    for (int f = 0; f < n; ++f) appended.row(f) += (1.0 - static_cast<double>(f + 1) / (n + 1)) * offset;
    after = std::move(appended);
  };
  blend(previous.dofs, next.dofs);
  if (body != nullptr) blend(previous.body, next.body);
}

}  // namespace

Eigen::MatrixXd sample_body_curves(const PrimitiveModule& module, int sample, const SynthesisBody& body) {
  if (sample < 0 || sample >= module.sample_count()) {
    throw std::out_of_range("sample_body_curves: sample " + std::to_string(sample) + " of " +
                            std::to_string(module.sample_count()));
  }
  return mixed(module, sample, body.segments, body.layout.values());
}

Synthesis synthesize(const Vocabulary& vocabulary, int normalized_frames, const SynthesisOptions& options,
                     const SynthesisBody* body) {
  if (std::string why = options.Validate(); !why.empty()) throw std::invalid_argument(why);
  if (vocabulary.behaviors.empty()) throw std::invalid_argument("synthesize: the vocabulary has no behaviors");
  const int behavior_count = static_cast<int>(vocabulary.behaviors.size());
  for (int b : options.behaviors) {
    if (b >= behavior_count) {
      throw std::invalid_argument("synthesize: behavior " + std::to_string(b) + " does not exist; the vocabulary has " +
                                  std::to_string(behavior_count));
    }
  }
  if (body != nullptr &&
      body->segments.cols() != static_cast<Eigen::Index>(normalized_frames) * body->layout.values()) {
    throw std::invalid_argument("synthesize: body curves have " + std::to_string(body->segments.cols()) +
                                " values per segment; expected " + std::to_string(normalized_frames) + " x " +
                                std::to_string(body->layout.values()));
  }
  std::mt19937_64 rng(options.seed);
  Synthesis out;
  out.behaviors = options.behaviors;
  if (out.behaviors.empty()) out.behaviors.push_back(static_cast<int>(uniform_index(rng, vocabulary.behaviors.size())));
  const int sequence = static_cast<int>(out.behaviors.size());
  const int total = options.frames_each > 0 ? options.frames_each * sequence : options.frames;
  // Behavior i plays until frame `until[i]`.
  std::vector<int> until(static_cast<std::size_t>(sequence));
  for (int i = 0; i < sequence; ++i) {
    until[static_cast<std::size_t>(i)] = static_cast<int>((static_cast<long long>(total) * (i + 1)) / sequence);
  }

  int behavior = out.behaviors.front();
  const auto components = [&](int b) -> const std::vector<int>& {
    return vocabulary.behaviors[static_cast<std::size_t>(b)].components;
  };
  // A candidate found outside the behavior asked for belongs to the first behavior that has
  // its primitive.
  const auto own = [&](std::vector<Candidate>& found) {
    for (Candidate& c : found) {
      for (int b = 0; c.behavior < 0 && b < behavior_count; ++b) {
        if (contains(components(b), c.primitive)) c.behavior = b;
      }
    }
  };
  int current = options.start_primitive;
  if (current >= 0 && !contains(components(behavior), current)) {
    throw std::invalid_argument("synthesize: primitive " + std::to_string(current) +
                                " is not a component of behavior " + std::to_string(behavior));
  }
  if (current < 0) current = components(behavior)[uniform_index(rng, components(behavior).size())];

  Synthesizer synth(vocabulary, normalized_frames, options, body);
  int sample = static_cast<int>(uniform_index(
      rng, static_cast<std::uint64_t>(vocabulary.primitives.at(static_cast<std::size_t>(current)).sample_count())));
  std::vector<Piece> pieces;
  pieces.push_back(synth.piece(current, sample, 0));
  int length = static_cast<int>(pieces.back().dofs.rows());
  out.pieces.push_back({behavior, current, sample, -1, 0, length, 0.0, 1.0, PieceReason::start});

  std::vector<int> all_primitives(vocabulary.primitives.size());
  for (std::size_t p = 0; p < all_primitives.size(); ++p) all_primitives[p] = static_cast<int>(p);
  int playing = 0;    // index into out.behaviors
  int cut_floor = 0;  // frames before it have been searched for a way out
  // A cut keeps at least kShortestEntry_s of the piece it cuts, so no stream of fragments.
  const int shortest_rows = std::max(1, static_cast<int>(std::ceil(kShortestEntry_s * options.fps)));
  while (length < total) {
    const auto transition = [&](int next) { return vocabulary.transitions(current, next); };
    const auto any = [](int) { return 1.0; };
    std::vector<Candidate> candidates;
    PieceReason reason = PieceReason::transition;
    if (playing + 1 < sequence && length >= until[static_cast<std::size_t>(playing)]) {
      // The next behavior of the sequence: by observed transition, else any component,
      // else the component sample nearest the stream's end (the user asked for it; the
      // blend smooths the seam).
      behavior = out.behaviors[static_cast<std::size_t>(++playing)];
      reason = PieceReason::next_behavior;
      candidates = synth.within_hop(current, sample, components(behavior), behavior, transition);
      if (candidates.empty()) candidates = synth.within_hop(current, sample, components(behavior), behavior, any);
      if (candidates.empty()) candidates.push_back(*synth.nearest(current, sample, components(behavior), behavior));
    } else {
      candidates = synth.within_hop(current, sample, components(behavior), behavior, transition);
      if (candidates.empty() && !options.strict) {
        const std::vector<int> self = {current};
        if (contains(components(behavior), current)) {
          reason = PieceReason::loop;
          candidates = synth.within_hop(current, sample, self, behavior, any);
        }
        if (candidates.empty()) {
          reason = PieceReason::within_behavior;
          candidates = synth.within_hop(current, sample, components(behavior), behavior, any);
        }
        if (candidates.empty()) {
          reason = PieceReason::linked_behavior;
          for (int linked : linked_behaviors(vocabulary, behavior)) {
            const std::vector<Candidate> more = synth.within_hop(current, sample, components(linked), linked, any);
            candidates.insert(candidates.end(), more.begin(), more.end());
          }
        }
        if (candidates.empty()) {
          reason = PieceReason::nearest;
          if (const auto best = synth.nearest(current, sample, all_primitives, -1);
              best && best->hop <= options.hop.threshold_deg) {
            candidates.push_back(*best);
            own(candidates);
          }
        }
      }
    }
    if (candidates.empty() && !options.strict) {
      // A dead end: go on into an exemplar where some frame of it lies near (a motion
      // graph's transition into a clip mid-way).
      candidates = synth.entries(pieces.back().dofs.bottomRows(1), all_primitives, components(behavior), behavior);
      own(candidates);
      if (!candidates.empty()) reason = PieceReason::enter_exemplar;
    }
    if (candidates.empty() && !options.strict) {
      // Still a dead end: leave the stream earlier, at its latest frame after the previous cut
      // where something starts within the hop threshold, as a motion graph leaves a clip
      // mid-way; the frames after it are dropped and a new draw goes on from there. Cuts only
      // move forward, so every frame is searched once and the stream grows.
      for (int i = static_cast<int>(pieces.size()) - 1; i >= 0 && candidates.empty(); --i) {
        const int start = out.pieces[static_cast<std::size_t>(i)].start_frame;
        const int rows = static_cast<int>(pieces[static_cast<std::size_t>(i)].dofs.rows());
        const int first = std::max({cut_floor - start, i == 0 ? 1 : 0, shortest_rows - 1});
        const int last = std::min(rows - 1, length - 2 - start);
        if (start + last < cut_floor) break;
        if (first > last) continue;
        auto [t, found] = synth.latest_exit(pieces[static_cast<std::size_t>(i)].dofs, first, last, all_primitives,
                                            components(behavior), behavior);
        if (t < 0) continue;
        pieces.resize(static_cast<std::size_t>(i) + 1);
        out.pieces.resize(static_cast<std::size_t>(i) + 1);
        Piece& kept = pieces.back();
        kept.dofs.conservativeResize(t + 1, Eigen::NoChange);
        if (body != nullptr) kept.body.conservativeResize(t + 1, Eigen::NoChange);
        length = start + t + 1;
        out.pieces.back().end_frame = length;
        current = out.pieces.back().primitive;
        own(found);
        reason = PieceReason::cut_back;
        candidates = std::move(found);
      }
      cut_floor = length;
    }
    if (candidates.empty()) {
      out.stop = SynthesisStop::no_candidates;
      break;
    }
    const Candidate chosen = draw(candidates, rng);
    Piece next = synth.piece(chosen.primitive, chosen.sample, chosen.entry);
    join(pieces.back(), next, body, options.blend_frames);
    const int rows = static_cast<int>(next.dofs.rows());
    SynthesisPiece record{
        chosen.behavior, chosen.primitive, chosen.sample, -1,
        length,          length + rows,    chosen.hop,    vocabulary.transitions(current, chosen.primitive),
        reason,          chosen.entry};
    const PrimitiveModule& module = vocabulary.primitives[static_cast<std::size_t>(chosen.primitive)];
    if (chosen.sample >= module.sample_count()) {
      record.sample = -1;
      record.exemplar = module.exemplars[static_cast<std::size_t>(chosen.sample - module.sample_count())];
    }
    out.pieces.push_back(record);
    length += rows;
    pieces.push_back(std::move(next));
    current = chosen.primitive;
    sample = chosen.sample;
  }

  const int total_frames = std::min(length, total);
  out.frames.resize(total_frames, pieces.front().dofs.cols());
  if (body != nullptr) out.body_frames.resize(total_frames, pieces.front().body.cols());
  int at = 0;
  for (const Piece& piece : pieces) {
    const int take = std::min<int>(static_cast<int>(piece.dofs.rows()), total_frames - at);
    if (take <= 0) break;
    out.frames.middleRows(at, take) = piece.dofs.topRows(take);
    if (body != nullptr) out.body_frames.middleRows(at, take) = piece.body.topRows(take);
    at += take;
  }
  if (!out.pieces.empty()) out.pieces.back().end_frame = std::min(out.pieces.back().end_frame, total_frames);
  while (out.pieces.size() > 1 && out.pieces.back().start_frame >= total_frames) out.pieces.pop_back();
  return out;
}

}  // namespace mv
