# Jenkins & Mataric's settings where the paper gives them: segments normalised to 100
# frames, 200 interpolated samples per primitive, c_ctn large and c_atn < 0 in the first
# pass, a large c_ctn and c_atn > 0 in the second (values from method-notes' reading).
segment:
  method: kcs
  normalized_frames: 100
derive:
  primitive_embedding: {mode: st, k: 8, c_ctn: 100, c_atn: -1, dims: 3}
  behavior_embedding: {mode: st, k: 4, c_ctn: 1000, c_atn: 10, dims: 2}
  behavior_grouping: second_pass
  sampling:
    samples: 200
synth:
  frames: 500
  fps: 30
  blend_frames: 0
  strict: true
  plant_feet: false
