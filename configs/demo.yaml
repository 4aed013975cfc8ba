# The README's main job on the bundled sample data (data/sample/): every stage at its
# documented default (configs/default.yaml lists every key). Keys not given keep their defaults.
# Relative paths are relative to this file's directory.
ingest:
  inputs: [../data/sample]
segment:
  method: kcs
derive:
  sampling:
    samples: 200
synth:
  frames: 500
  fps: 30
output: ../out/demo
