// Loads a BVH file with three.js's BVHLoader (an independent parser) and prints what it
// found as JSON: {bones, endSites, frames, frameTime, boneNames}. three.js counts each End
// Site as a bone (named "ENDSITE"), so bones = joints + end sites. The loader reports
// malformed input through console.error rather than by throwing: any such message, or an
// exception, is a failure (exit 1).
// Usage: node load_bvh.mjs file.bvh
import { readFileSync } from 'node:fs';
import { BVHLoader } from 'three/addons/loaders/BVHLoader.js';

function fail(message) {
  process.stderr.write(`load_bvh: ${message}\n`);
  process.exit(1);
}

if (process.argv.length !== 3) fail('usage: node load_bvh.mjs file.bvh');
const errors = [];
console.error = (...args) => errors.push(args.join(' '));
console.warn = (...args) => errors.push(args.join(' '));

let result;
try {
  result = new BVHLoader().parse(readFileSync(process.argv[2], 'utf8'));
} catch (e) {
  fail(`${process.argv[2]}: ${e.message}`);
}
if (errors.length > 0) fail(`${process.argv[2]}: ${errors.join('; ')}`);

const bones = result.skeleton.bones;
const tracks = result.clip.tracks;
if (tracks.length === 0) fail(`${process.argv[2]}: no animation tracks`);
// Every joint's track has one key per frame at i * frameTime.
const times = tracks[0].times;
for (const track of tracks) {
  if (track.times.length !== times.length) fail(`${track.name}: ${track.times.length} keys, expected ${times.length}`);
  for (const value of track.values) if (!Number.isFinite(value)) fail(`${track.name}: non-finite value`);
}
process.stdout.write(JSON.stringify({
  bones: bones.length,
  endSites: bones.filter((bone) => bone.name === 'ENDSITE').length,
  frames: times.length,
  frameTime: times.length > 1 ? times[1] - times[0] : null,
  boneNames: bones.map((bone) => bone.name),
}) + '\n');
