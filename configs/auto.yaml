# Label-free, frame-rate-independent derivation (issue #12; docs/results.md "Label-free selection"):
# every pass's k, dimension and separation chosen per session from the data (derive.auto),
# and KCS boundaries placed at the earliest near-maximum of a stroke's plateau instead of the
# strict maximum that capture jitter moves (segment.kcs.tie_tolerance), so that the same take
# at 30 and 120 Hz is cut at the same instants. Use it for unlabelled takes:
#   motionvocab segment --archive A.h5 --config configs/auto.yaml
#   motionvocab derive  --archive A.h5 --config configs/auto.yaml
# Keys not given keep their defaults (configs/default.yaml). The tolerance stays 0 in the
# defaults because without auto it costs the tuned reference reading on 86_01.
segment:
  kcs:
    tie_tolerance: 0.005
# Behaviors come from the paper's second pass, whose parameters auto chooses; the shipped
# default groups behaviors as regimes instead (docs/quality.md compares the two).
derive:
  auto: true
  behavior_grouping: second_pass
