#include "jobs/stages/classify_stage.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

#include "engine/segment/segmentation.hpp"
#include "engine/segment/skeleton_profile.hpp"
#include "io/archive/archive_layout.hpp"
#include "io/archive/segmentation_store.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "io/config/config.hpp"
#include "io/config/profiles.hpp"
#include "io/motion/motion_file.hpp"
#include "io/motion/parse_error.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/global_derive_stage.hpp"

namespace mv::jobs {

namespace {

/// What classification needs from the archive, read once for all inputs.
struct Reference {
  io::StoredPrimitiveEmbedding stored;
  DeriveInput input;
  VocabularyOptions options;
  io::SegmentConfig segment;
  ExtensionOptions extension_options;
};

/// The config a stage's stored parameters describe (the other sections at their defaults).
io::Config config_from_stamp(const io::StageStamp& stamp, const std::string& where) {
  if (stamp.params.empty()) throw std::invalid_argument(where + " records no parameters");
  return io::parse_config(stamp.params, where);
}

Reference read_reference(const io::ArchiveReader& archive, const std::string& vocabulary) {
  const bool global = vocabulary == kGlobalVocabulary;
  const std::string root = io::layout::vocab_path(vocabulary);
  if (!io::has_vocabulary(archive, vocabulary)) {
    throw std::invalid_argument("no vocabulary at " + root + " in " + archive.path() +
                                (global
                                     ? ": run `motionvocab derive --global` first, or name a session with --vocabulary"
                                     : ": derive the session first"));
  }
  Reference r;
  r.stored = io::read_primitive_embedding(archive, vocabulary);
  std::vector<std::string> sessions{vocabulary};
  if (global) {
    GlobalDeriveInput g = global_derive_input(archive);
    r.input = std::move(g.input);
    sessions = std::move(g.sessions);
  } else {
    r.input = derive_input(archive, vocabulary);
  }
  const Eigen::Index n = r.stored.embedding.rows();
  // The same segments as at derivation, not only as many (a re-segmented stream can keep its count).
  const bool same_segments = r.input.origin.stream_of == r.stored.origin.stream_of &&
                             r.input.origin.start == r.stored.origin.start && r.input.origin.end == r.stored.origin.end;
  if (r.input.segments.vectors.rows() != n || r.input.dof_names != r.stored.dof_names || !same_segments) {
    throw std::invalid_argument(root + " was derived from " + std::to_string(n) + " segments, the archive now holds " +
                                std::to_string(r.input.segments.vectors.rows()) + " with " +
                                std::to_string(r.input.dof_names.size()) + " DOFs" +
                                (same_segments ? "" : ", not the same ones") + ": derive it again");
  }
  const io::Config derived_with = config_from_stamp(r.stored.stamp, root);
  r.options = derived_with.derive;
  if (global) derived_with.global.apply(r.options);
  r.options = options_chosen(archive, root, r.options);
  const io::SessionInfo first = archive.session(sessions.front());
  const std::string stream_path = sessions.front() + "/" + first.streams.front().name;
  r.segment =
      config_from_stamp(io::read_segmentation_stamp(archive, sessions.front(), first.streams.front().name), stream_path)
          .segment;
  if (r.segment.options.method == SegmenterKind::kManual) {
    throw std::invalid_argument("the archive's sessions were segmented manually (" + stream_path +
                                "); a new take has no boundaries to read: segment the archive with kcs or fixed");
  }
  const StIsomapOptions& first_pass = r.options.primitive_embedding;
  r.extension_options.k = first_pass.k;
  r.extension_options.c_ctn = first_pass.mode == EmbeddingMode::st ? first_pass.c_ctn : 1.0;
  spdlog::info("{}: {} segments, {} primitives; graph rebuilt with k = {}", root, n, r.stored.primitive_count,
               first_pass.k);
  return r;
}

/// Columns of `normalized` (frames × DOFs, frame-major) reordered to `dofs`.
Eigen::MatrixXf reorder_dofs(const Eigen::MatrixXf& normalized, const std::vector<std::string>& from,
                             const std::vector<std::string>& to, int frames, const std::string& input) {
  std::vector<Eigen::Index> source;
  for (const std::string& dof : to) {
    const auto it = std::find(from.begin(), from.end(), dof);
    if (it == from.end()) {
      throw std::invalid_argument(input + ": has no DOF '" + dof + "', which the vocabulary's segments have");
    }
    source.push_back(it - from.begin());
  }
  const Eigen::Index d_from = static_cast<Eigen::Index>(from.size());
  const Eigen::Index d_to = static_cast<Eigen::Index>(to.size());
  Eigen::MatrixXf out(normalized.rows(), frames * d_to);
  for (int f = 0; f < frames; ++f) {
    for (Eigen::Index d = 0; d < d_to; ++d)
      out.col(f * d_to + d) = normalized.col(f * d_from + source[static_cast<size_t>(d)]);
  }
  return out;
}

ClassifiedFile classify_file(const EmbeddingExtension& extension, const Reference& r, const ClassifyRequest& request,
                             const std::string& input) {
  ClassifiedFile file;
  file.input = input;
  const Motion motion = io::read_motion_file(input, request.asf, request.amc_fps);
  file.frame_time_s = motion.frame_time_s;
  const ResolvedProfile profile = resolve_profile(motion.skeleton, io::load_profiles(r.segment.profiles));
  const SessionSegmentation segmentation =
      segment_session(std::span<const Motion>(&motion, 1), profile, r.segment.options);
  const StreamSegmentation& stream = segmentation.streams.front();
  if (stream.segments.empty()) throw std::invalid_argument(input + ": no segments found");
  const int frames = r.stored.normalized_frames;
  const PointMatrix take =
      reorder_dofs(stream.normalized, segmentation.dof_names, r.stored.dof_names, frames, input).cast<double>();
  const std::vector<PrimitiveAssignment> assigned =
      classify_segments(extension, r.stored.primitive_of, r.stored.primitive_count, take, r.extension_options);
  const double values = static_cast<double>(take.cols());
  for (size_t i = 0; i < assigned.size(); ++i) {
    ClassifiedSegment s;
    s.start = stream.segments[i].start;
    s.end = stream.segments[i].end;
    s.assignment = assigned[i];
    s.nearest_rms_deg = assigned[i].placement.nearest_distance / std::sqrt(values);
    file.segments.push_back(std::move(s));
  }
  return file;
}

}  // namespace

nlohmann::json ClassifyResult::ToJson() const {
  nlohmann::json j;
  j["vocabulary"] = vocabulary;
  j["primitives"] = primitive_count;
  j["archived_segments"] = archived_segments;
  j["files"] = nlohmann::json::array();
  for (const ClassifiedFile& f : files) {
    nlohmann::json jf;
    jf["input"] = f.input;
    if (!f.error.empty()) jf["error"] = f.error;
    jf["segments"] = nlohmann::json::array();
    for (const ClassifiedSegment& s : f.segments) {
      const PrimitiveAssignment& a = s.assignment;
      jf["segments"].push_back(
          {{"start_frame", s.start},
           {"end_frame", s.end},
           {"start_s", s.start * f.frame_time_s},
           {"end_s", s.end * f.frame_time_s},
           {"primitive", a.primitive},
           {"distance", a.distance},
           {"runner_up", a.runner_up},
           {"runner_up_distance", a.runner_up_distance},
           {"confidence", a.confidence},
           {"coordinates", std::vector<double>(a.placement.coordinates.data(),
                                               a.placement.coordinates.data() + a.placement.coordinates.size())},
           {"nearest_segment", a.placement.nearest},
           {"nearest_rms_deg", s.nearest_rms_deg},
           {"ctn_edges", a.placement.ctn_edges}});
    }
    j["files"].push_back(std::move(jf));
  }
  return j;
}

ClassifyResult classify_files(const io::ArchiveReader& archive, const ClassifyRequest& request) {
  Reference r = read_reference(archive, request.vocabulary);
  const EmbeddingExtension extension = primitive_extension(r.input.segments, r.stored.embedding, r.options);
  r.input.segments.vectors.resize(0, 0);  // the extension holds its own copy
  ClassifyResult result;
  result.vocabulary = request.vocabulary;
  result.primitive_count = r.stored.primitive_count;
  result.archived_segments = extension.size();
  for (const std::string& input : request.inputs) {
    try {
      result.files.push_back(classify_file(extension, r, request, input));
      spdlog::info("{}: {} segments classified", input, result.files.back().segments.size());
    } catch (const io::ParseError& e) {
      result.files.push_back({input, 0.0, {}, e.what()});
    } catch (const std::invalid_argument& e) {
      result.files.push_back({input, 0.0, {}, e.what()});
    }
    if (!result.files.back().error.empty()) spdlog::error("{}: not classified: {}", input, result.files.back().error);
  }
  return result;
}

}  // namespace mv::jobs
