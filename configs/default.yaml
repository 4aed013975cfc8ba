# motionvocab configuration: every key with its default (motionvocab config --print-defaults).

# reading capture files into the archive
ingest:
  inputs: []  # files or directories to ingest (run --input replaces them)
  grouping: "per_file"  # sessions: one per file, per directory, or per file-name pattern
  session_pattern: "^([^_]+)_"  # regex on file stems for per_pattern; group 1 names the session
  asf: ""  # ASF skeleton for AMC files without a single .asf beside them
  amc_fps: 120  # frame rate recorded for AMC files, > 0

# segmentation and time normalisation (paper 4.1)
segment:
  method: "kcs"  # kcs (Kinematic Centroid Segmentation), fixed (uniform windows) or manual (boundaries from manual_labels)
  normalized_frames: 100  # frames every segment is resampled to (paper: 100), >= 4
  exclude_reference_pose: true  # leave out a converter's static reference pose at frame 0
  moving_channel_tolerance_deg: 0.01  # channels whose range over the session stays below this (degrees) are left out, >= 0
  profiles: []  # extra skeleton profile files (configs/profiles/*.yaml format), tried first
  manual_labels: ""  # CSV session,start_frame,end_frame[,label] for method manual
  # Kinematic Centroid Segmentation
  kcs:
    threshold: 0.064  # distance a centroid must move from the last boundary, > 0 (in threshold_unit)
    threshold_unit: "body_height"  # body_height (fraction of the rest-pose height; transfers across subjects and units) or skeleton_units
    window_s: 0.25  # half-width of the window a boundary must be the maximum of, seconds, >= 0
    merge_gap_s: 0.25  # substructure boundaries closer than this merge, seconds, >= 0
    min_segment_s: 0.25  # no segment is shorter, seconds, >= 0
    tie_tolerance: 0  # distances within this fraction of the threshold of a window's maximum tie, the earliest is the boundary; 0 = the strict maximum, in [0, 1)
  # uniform windows
  fixed:
    length_s: 0.75  # window length, seconds, > 0
    overlap_s: 0  # overlap of consecutive windows, seconds, in [0, length_s)

# primitives and behaviors (paper 4.2-4.3)
derive:
  # first ST-Isomap pass over the normalised segments
  primitive_embedding:
    mode: "st"  # st (spatio-temporal Isomap, the paper's method), spatial (plain Isomap) or pca (linear baseline)
    neighborhood: "k_nearest"  # k_nearest or epsilon_ball neighbourhoods
    k: 8  # neighbours per point (k_nearest), >= 1
    epsilon: 0  # neighbourhood radius (epsilon_ball), input units, > 0
    metric: "euclidean"  # euclidean, or phase_space (positions concatenated with velocities)
    velocity_weight: 1  # weight of velocities in phase space, > 0
    dims: 3  # embedding dimensions, >= 1
    c_ctn: 100  # distance divisor for common temporal neighbours, >= 1
    c_atn: -1  # distance divisor for adjacent temporal neighbours; negative keeps the spatial distance
    trivial_window: 0  # same-sequence points this close in index are not spatial neighbours (0 for segments)
    join_components: true  # join a disconnected graph by its shortest links (as scikit-learn does)
    lanczos_vectors: 0  # Lanczos basis size, 0 = automatic
    max_restarts: 1000  # Lanczos restarts before giving up
    eigen_tolerance: 1e-10  # eigensolver relative tolerance
    residual_variance: true  # compute the residual variance per dimension
  # sweep-and-prune of the first embedding into primitive feature groups
  primitive_clustering:
    mode: "relative"  # relative: separation = relative_separation x RMS radius of the embedding; absolute: absolute_separation
    relative_separation: 0.02  # box side as a fraction of the embedding's RMS radius, > 0
    absolute_separation: 0  # box side in embedding units (mode absolute), > 0
  # second ST-Isomap pass over the first embedding
  behavior_embedding:
    mode: "st"  # st (spatio-temporal Isomap, the paper's method), spatial (plain Isomap) or pca (linear baseline)
    neighborhood: "k_nearest"  # k_nearest or epsilon_ball neighbourhoods
    k: 4  # neighbours per point (k_nearest), >= 1
    epsilon: 0  # neighbourhood radius (epsilon_ball), input units, > 0
    metric: "euclidean"  # euclidean, or phase_space (positions concatenated with velocities)
    velocity_weight: 1  # weight of velocities in phase space, > 0
    dims: 2  # embedding dimensions, >= 1
    c_ctn: 1000  # distance divisor for common temporal neighbours, >= 1
    c_atn: 10  # distance divisor for adjacent temporal neighbours; negative keeps the spatial distance
    trivial_window: 0  # same-sequence points this close in index are not spatial neighbours (0 for segments)
    join_components: true  # join a disconnected graph by its shortest links (as scikit-learn does)
    lanczos_vectors: 0  # Lanczos basis size, 0 = automatic
    max_restarts: 1000  # Lanczos restarts before giving up
    eigen_tolerance: 1e-10  # eigensolver relative tolerance
    residual_variance: true  # compute the residual variance per dimension
  # sweep-and-prune of the second embedding into behavior feature groups
  behavior_clustering:
    mode: "relative"  # relative: separation = relative_separation x RMS radius of the embedding; absolute: absolute_separation
    relative_separation: 0.05  # box side as a fraction of the embedding's RMS radius, > 0
    absolute_separation: 0  # box side in embedding units (mode absolute), > 0
  behavior_grouping: "regimes"  # regimes (k-means of the segments' whole-body statistics with temporal context, the number of behaviors chosen by silhouette; the shipped default, docs/quality.md), second_pass (clusters of the second ST-Isomap pass, the paper's) or transitions (communities of the primitive transition graph by greedy modularity; the second pass still runs for its embedding)
  # behaviors as regimes in time (behavior_grouping regimes)
  regimes:
    # embedding of the standardised segment statistics
    embedding:
      mode: "pca"  # st (spatio-temporal Isomap, the paper's method), spatial (plain Isomap) or pca (linear baseline)
      neighborhood: "k_nearest"  # k_nearest or epsilon_ball neighbourhoods
      k: 8  # neighbours per point (k_nearest), >= 1
      epsilon: 0  # neighbourhood radius (epsilon_ball), input units, > 0
      metric: "euclidean"  # euclidean, or phase_space (positions concatenated with velocities)
      velocity_weight: 1  # weight of velocities in phase space, > 0
      dims: 15  # embedding dimensions, >= 1
      c_ctn: 100  # distance divisor for common temporal neighbours, >= 1
      c_atn: 1  # distance divisor for adjacent temporal neighbours; negative keeps the spatial distance
      trivial_window: 0  # same-sequence points this close in index are not spatial neighbours (0 for segments)
      join_components: true  # join a disconnected graph by its shortest links (as scikit-learn does)
      lanczos_vectors: 0  # Lanczos basis size, 0 = automatic
      max_restarts: 1000  # Lanczos restarts before giving up
      eigen_tolerance: 1e-10  # eigensolver relative tolerance
      residual_variance: true  # compute the residual variance per dimension
    min_angle_spread_deg: 1  # statistics of rotation channels that vary less than this over the segments (degrees) are left out, >= 0
    context_segments: 1  # each embedded segment averaged with this many neighbours either side, >= 0
    min_behaviors: 2  # fewest behaviors tried, >= 2
    max_behaviors: 12  # most behaviors tried (capped at segments - 1), >= min_behaviors
    silhouette_sample: 2000  # segments the silhouette is averaged over at most, >= 2
    restarts: 10  # k-means++ starts per number of behaviors, >= 1
    seed: 1  # seed of the k-means++ draws
  # new motions interpolated per primitive
  sampling:
    samples: 200  # samples per primitive (paper: 200), >= 1
    seed: 1  # seed of the sample points
    # Shepard interpolation
    shepard:
      power: 2  # inverse-distance power, > 0
  # joint-space continuity at seams
  hop:
    threshold_deg: 5  # largest RMS-over-DOFs posture jump at a seam, degrees, >= 0
  auto: false  # choose both passes' k (smallest connected and stable), the primitive dims (residual-variance elbow), the behavior dims and separation (sequence modularity x stability under perturbation) and the primitive separation (primitives of consecutive segments predict their successors') from the data instead of the values above; the choice and its evidence are in the vocabulary's summary. On 86_01 within 0.05 of the tuned reading at 120 and 30 Hz; on generated sessions (docs/results.md)

# one vocabulary across all sessions of an archive (derive --global)
global:
  enabled: false  # run: derive the global vocabulary after every session (derive --global does it on demand)
  method: "auto"  # auto (exact, blockwise or landmark by the number of segments), exact, blockwise or landmark
  exact_max_points: 20000  # auto: exact (N x N in memory) up to this many segments
  blockwise_max_points: 60000  # auto: blockwise (N x N on disk) up to this many, landmark above
  block_rows: 64  # sources per block of shortest paths, >= 1
  landmarks: 500  # landmarks of the landmark method, >= 3
  landmark_seed: 1  # seed of the first landmark
  scratch_dir: ""  # directory of the blockwise scratch file and the kept geodesics; empty = beside the archive
  incremental: false  # keep the primitive pass's geodesics and graph (N x N floats beside the archive) so that the next derive after sessions are appended updates them instead of recomputing all pairs; not with the landmark method. Experimental: on generated capture the update measured slower than a full recompute (docs/hours-scale.md)

# motion synthesis from behaviors (paper 5)
synth:
  frames: 500  # frames of each synthesised stream, >= 1
  fps: 30  # frame rate of the synthesised BVH, > 0
  seed: 1  # seed of the synthesis draws
  blend_frames: 8  # frames over which a seam's posture offset is blended out; 0 = off (the paper)
  strict: false  # stop at the first step without a transition candidate (the paper); off: loop the primitive, then other components, linked behaviors, any primitive within the hop threshold
  plant_feet: true  # hold feet on the floor still by moving the root instead (off: the paper)
  every_behavior: true  # one stream per behavior of every session (else one random behavior)
  # append candidates must start this close to the stream's last frame
  hop:
    threshold_deg: 5  # degrees RMS over DOFs, >= 0
output: "out"  # output directory of run: archive.h5, synthesised motion, report
threads: 0  # worker threads, 0 = all cores
max_sessions_in_flight: 2  # sessions processed at once by run (bounds memory), >= 1
