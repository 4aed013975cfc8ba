#pragma once
// The one description of every config key: name, field, comment. A visitor walks it to
// read a config (ReadVisitor), to print the documented defaults, or to write the
// canonical parameter text that keys resumable stages (WriteVisitor). YAML keys are the
// option structs' field names, so an option's Validate() message names its key path.

#include <string>
#include <utility>
#include <vector>

#include "io/config/config.hpp"

namespace mv::io::schema {

template <class E>
using Choices = std::vector<std::pair<const char*, E>>;

template <class V>
void visit(V& v, StIsomapOptions& o) {
  v.choice("mode", o.mode,
           Choices<EmbeddingMode>{
               {"st", EmbeddingMode::st}, {"spatial", EmbeddingMode::spatial}, {"pca", EmbeddingMode::pca}},
           "st (spatio-temporal Isomap, the paper's method), spatial (plain Isomap) or pca (linear baseline)");
  v.choice("neighborhood", o.neighborhood,
           Choices<NeighborhoodType>{{"k_nearest", NeighborhoodType::k_nearest},
                                     {"epsilon_ball", NeighborhoodType::epsilon_ball}},
           "k_nearest or epsilon_ball neighbourhoods");
  v.field("k", o.k, "neighbours per point (k_nearest), >= 1");
  v.field("epsilon", o.epsilon, "neighbourhood radius (epsilon_ball), input units, > 0");
  v.choice(
      "metric", o.metric,
      Choices<DistanceMetric>{{"euclidean", DistanceMetric::euclidean}, {"phase_space", DistanceMetric::phase_space}},
      "euclidean, or phase_space (positions concatenated with velocities)");
  v.field("velocity_weight", o.velocity_weight, "weight of velocities in phase space, > 0");
  v.field("dims", o.dims, "embedding dimensions, >= 1");
  v.field("c_ctn", o.c_ctn, "distance divisor for common temporal neighbours, >= 1");
  v.field("c_atn", o.c_atn, "distance divisor for adjacent temporal neighbours; negative keeps the spatial distance");
  v.field("trivial_window", o.trivial_window,
          "same-sequence points this close in index are not spatial neighbours (0 for segments)");
  v.field("join_components", o.join_components,
          "join a disconnected graph by its shortest links (as scikit-learn does)");
  v.field("lanczos_vectors", o.lanczos_vectors, "Lanczos basis size, 0 = automatic");
  v.field("max_restarts", o.max_restarts, "Lanczos restarts before giving up");
  v.field("eigen_tolerance", o.eigen_tolerance, "eigensolver relative tolerance");
  v.field("residual_variance", o.residual_variance, "compute the residual variance per dimension");
  v.validate(o.Validate());
}

template <class V>
void visit(V& v, SweepAndPruneOptions& o) {
  v.choice("mode", o.mode,
           Choices<SeparationMode>{{"relative", SeparationMode::relative}, {"absolute", SeparationMode::absolute}},
           "relative: separation = relative_separation x RMS radius of the embedding; absolute: absolute_separation");
  v.field("relative_separation", o.relative_separation, "box side as a fraction of the embedding's RMS radius, > 0");
  v.field("absolute_separation", o.absolute_separation, "box side in embedding units (mode absolute), > 0");
  v.validate(o.Validate());
}

template <class V>
void visit(V& v, VocabularyOptions& o) {
  v.section("primitive_embedding", "first ST-Isomap pass over the normalised segments",
            [&](V& s) { visit(s, o.primitive_embedding); });
  v.section("primitive_clustering", "sweep-and-prune of the first embedding into primitive feature groups",
            [&](V& s) { visit(s, o.primitive_clustering); });
  v.section("behavior_embedding", "second ST-Isomap pass over the first embedding",
            [&](V& s) { visit(s, o.behavior_embedding); });
  v.section("behavior_clustering", "sweep-and-prune of the second embedding into behavior feature groups",
            [&](V& s) { visit(s, o.behavior_clustering); });
  v.choice("behavior_grouping", o.behavior_grouping,
           Choices<BehaviorGrouping>{{"second_pass", BehaviorGrouping::second_pass},
                                     {"transitions", BehaviorGrouping::transitions},
                                     {"regimes", BehaviorGrouping::regimes}},
           "regimes (k-means of the segments' whole-body statistics with temporal context, the number of behaviors "
           "chosen by silhouette; the shipped default, docs/quality.md), second_pass (clusters of the second ST-Isomap "
           "pass, the paper's) or transitions (communities of the primitive transition graph by greedy modularity; the "
           "second pass still runs for its embedding)");
  v.section("regimes", "behaviors as regimes in time (behavior_grouping regimes)", [&](V& s) {
    s.section("embedding", "embedding of the standardised segment statistics",
              [&](V& t) { visit(t, o.regimes.embedding); });
    s.field("min_angle_spread_deg", o.regimes.min_angle_spread_deg,
            "statistics of rotation channels that vary less than this over the segments (degrees) are left out, >= 0");
    s.field("context_segments", o.regimes.context_segments,
            "each embedded segment averaged with this many neighbours either side, >= 0");
    s.field("min_behaviors", o.regimes.min_behaviors, "fewest behaviors tried, >= 2");
    s.field("max_behaviors", o.regimes.max_behaviors,
            "most behaviors tried (capped at segments - 1), >= min_behaviors");
    s.field("silhouette_sample", o.regimes.silhouette_sample, "segments the silhouette is averaged over at most, >= 2");
    s.field("restarts", o.regimes.k_means.restarts, "k-means++ starts per number of behaviors, >= 1");
    s.field("seed", o.regimes.k_means.seed, "seed of the k-means++ draws");
  });
  v.section("sampling", "new motions interpolated per primitive", [&](V& s) {
    s.field("samples", o.sampling.samples, "samples per primitive (paper: 200), >= 1");
    s.field("seed", o.sampling.seed, "seed of the sample points");
    s.section("shepard", "Shepard interpolation",
              [&](V& t) { t.field("power", o.sampling.shepard.power, "inverse-distance power, > 0"); });
  });
  v.section("hop", "joint-space continuity at seams", [&](V& s) {
    s.field("threshold_deg", o.hop.threshold_deg, "largest RMS-over-DOFs posture jump at a seam, degrees, >= 0");
  });
  v.field("auto", o.auto_select,
          "choose both passes' k (smallest connected and stable), the primitive dims (residual-variance elbow), the "
          "behavior dims and separation (sequence modularity x stability under perturbation) and the primitive "
          "separation (primitives of consecutive segments predict their successors') from the data instead of the "
          "values above; the choice and its "
          "evidence are in the vocabulary's summary. On 86_01 within 0.05 of the tuned reading at 120 and 30 Hz; "
          "on generated sessions (docs/results.md)");
  v.validate(o.Validate());
}

template <class V>
void visit(V& v, SegmentConfig& c) {
  SegmentOptions& o = c.options;
  v.choice("method", o.method,
           Choices<SegmenterKind>{
               {"kcs", SegmenterKind::kKcs}, {"fixed", SegmenterKind::kFixed}, {"manual", SegmenterKind::kManual}},
           "kcs (Kinematic Centroid Segmentation), fixed (uniform windows) or manual (boundaries from manual_labels)");
  v.field("normalized_frames", o.normalized_frames, "frames every segment is resampled to (paper: 100), >= 4");
  v.field("exclude_reference_pose", o.exclude_reference_pose,
          "leave out a converter's static reference pose at frame 0");
  v.field("moving_channel_tolerance_deg", o.moving_channel_tolerance_deg,
          "channels whose range over the session stays below this (degrees) are left out, >= 0");
  v.field("profiles", c.profiles, "extra skeleton profile files (configs/profiles/*.yaml format), tried first");
  v.field("manual_labels", c.manual_labels, "CSV session,start_frame,end_frame[,label] for method manual");
  v.section("kcs", "Kinematic Centroid Segmentation", [&](V& s) {
    s.field("threshold", o.kcs.threshold,
            "distance a centroid must move from the last boundary, > 0 (in threshold_unit)");
    s.choice("threshold_unit", o.kcs.threshold_unit,
             Choices<ThresholdUnit>{{"body_height", ThresholdUnit::kBodyHeight},
                                    {"skeleton_units", ThresholdUnit::kSkeletonUnits}},
             "body_height (fraction of the rest-pose height; transfers across subjects and units) or skeleton_units");
    s.field("window_s", o.kcs.window_s, "half-width of the window a boundary must be the maximum of, seconds, >= 0");
    s.field("merge_gap_s", o.kcs.merge_gap_s, "substructure boundaries closer than this merge, seconds, >= 0");
    s.field("min_segment_s", o.kcs.min_segment_s, "no segment is shorter, seconds, >= 0");
    s.field("tie_tolerance", o.kcs.tie_tolerance,
            "distances within this fraction of the threshold of a window's maximum tie, the earliest is the boundary; "
            "0 = the strict maximum, in [0, 1)");
  });
  v.section("fixed", "uniform windows", [&](V& s) {
    s.field("length_s", o.fixed.length_s, "window length, seconds, > 0");
    s.field("overlap_s", o.fixed.overlap_s, "overlap of consecutive windows, seconds, in [0, length_s)");
  });
  v.validate(o.Validate());
}

template <class V>
void visit(V& v, SynthConfig& c) {
  SynthesisOptions& o = c.options;
  v.field("frames", o.frames, "frames of each synthesised stream, >= 1");
  v.field("fps", o.fps, "frame rate of the synthesised BVH, > 0");
  v.field("seed", o.seed, "seed of the synthesis draws");
  v.field("blend_frames", o.blend_frames,
          "frames over which a seam's posture offset is blended out; 0 = off (the paper)");
  v.field("strict", o.strict,
          "stop at the first step without a transition candidate (the paper); off: loop the primitive, then other "
          "components, linked behaviors, any primitive within the hop threshold");
  v.field("plant_feet", o.plant_feet, "hold feet on the floor still by moving the root instead (off: the paper)");
  v.field("every_behavior", c.every_behavior, "one stream per behavior of every session (else one random behavior)");
  v.section("hop", "append candidates must start this close to the stream's last frame",
            [&](V& s) { s.field("threshold_deg", o.hop.threshold_deg, "degrees RMS over DOFs, >= 0"); });
  v.validate(o.Validate());
}

template <class V>
void visit(V& v, IngestConfig& c) {
  v.field("inputs", c.inputs, "files or directories to ingest (run --input replaces them)");
  v.choice("grouping", c.grouping,
           Choices<SessionGrouping>{{"per_file", SessionGrouping::per_file},
                                    {"per_directory", SessionGrouping::per_directory},
                                    {"per_pattern", SessionGrouping::per_pattern}},
           "sessions: one per file, per directory, or per file-name pattern");
  v.field("session_pattern", c.session_pattern, "regex on file stems for per_pattern; group 1 names the session");
  v.field("asf", c.asf, "ASF skeleton for AMC files without a single .asf beside them");
  v.field("amc_fps", c.amc_fps, "frame rate recorded for AMC files, > 0");
  if (!(c.amc_fps > 0)) v.validate("amc_fps = " + std::to_string(c.amc_fps) + "; violated: amc_fps > 0");
}

template <class V>
void visit(V& v, GlobalConfig& c) {
  v.field("enabled", c.enabled,
          "run: derive the global vocabulary after every session (derive --global does it on demand)");
  v.choice("method", c.method,
           Choices<GeodesicMethod>{{"auto", GeodesicMethod::automatic},
                                   {"exact", GeodesicMethod::exact},
                                   {"blockwise", GeodesicMethod::blockwise},
                                   {"landmark", GeodesicMethod::landmark}},
           "auto (exact, blockwise or landmark by the number of segments), exact, blockwise or landmark");
  v.field("exact_max_points", c.exact_max_points, "auto: exact (N x N in memory) up to this many segments");
  v.field("blockwise_max_points", c.blockwise_max_points,
          "auto: blockwise (N x N on disk) up to this many, landmark above");
  v.field("block_rows", c.block_rows, "sources per block of shortest paths, >= 1");
  v.field("landmarks", c.landmarks, "landmarks of the landmark method, >= 3");
  v.field("landmark_seed", c.landmark_seed, "seed of the first landmark");
  v.field("scratch_dir", c.scratch_dir,
          "directory of the blockwise scratch file and the kept geodesics; empty = beside the archive");
  v.field("incremental", c.incremental,
          "keep the primitive pass's geodesics and graph (N x N floats beside the archive) so that the next derive "
          "after sessions are appended updates them instead of recomputing all pairs; not with the landmark method. "
          "Experimental: on generated capture the update measured slower than a full recompute (docs/hours-scale.md)");
  v.validate(c.Validate());
}

template <class V>
void visit(V& v, Config& c) {
  v.section("ingest", "reading capture files into the archive", [&](V& s) { visit(s, c.ingest); });
  v.section("segment", "segmentation and time normalisation (paper 4.1)", [&](V& s) { visit(s, c.segment); });
  v.section("derive", "primitives and behaviors (paper 4.2-4.3)", [&](V& s) { visit(s, c.derive); });
  v.section("global", "one vocabulary across all sessions of an archive (derive --global)",
            [&](V& s) { visit(s, c.global); });
  v.section("synth", "motion synthesis from behaviors (paper 5)", [&](V& s) { visit(s, c.synth); });
  v.field("output", c.output, "output directory of run: archive.h5, synthesised motion, report");
  v.field("threads", c.threads, "worker threads, 0 = all cores");
  v.field("max_sessions_in_flight", c.max_sessions_in_flight,
          "sessions processed at once by run (bounds memory), >= 1");
  if (c.threads < 0) v.validate("threads = " + std::to_string(c.threads) + "; violated: threads >= 0");
  if (c.max_sessions_in_flight < 1) {
    v.validate("max_sessions_in_flight = " + std::to_string(c.max_sessions_in_flight) +
               "; violated: max_sessions_in_flight >= 1");
  }
}

}  // namespace mv::io::schema
