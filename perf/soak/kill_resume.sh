#!/usr/bin/env bash
# Soak: SIGKILL a multi-session job at random moments, resume it each time, and check the
# final archive's /vocab datasets and the synthesised files equal a clean run's.
# Usage: perf/soak/kill_resume.sh [BUILD_DIR] [KILLS] [OUT_DIR]
#   defaults: build/ 20 out/soak. MV_SOAK_SEED seeds the kill moments (default 1).
# The job is `motionvocab run configs/demo.yaml` on data/sample/ (4 sessions) when the
# binary has `run`; otherwise the stage commands in demo order (ingest, segment, derive,
# synth per session). Each attempt runs in its own process group, killed whole.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
kills=${2:-20}
out=${3:-$root/out/soak}
bin=$build/motionvocab
config=$root/configs/demo.yaml
RANDOM=${MV_SOAK_SEED:-1}
py=/usr/bin/python3

if "$bin" run --help >/dev/null 2>&1; then mode=run; else mode=stages; fi

# One attempt of the whole job into $1 (archive $1/archive.h5, synthesised files $1/synth).
job() {
  local dir=$1
  if [ "$mode" = run ]; then
    "$bin" --quiet run "$config" --input "$root/data/sample" --output "$dir" --progress none
    return
  fi
  local archive=$dir/archive.h5 status=0
  mkdir -p "$dir"
  "$bin" --quiet ingest --archive "$archive" "$root/data/sample" || status=$?
  [ "$status" -le 2 ] || return "$status"
  "$bin" --quiet segment --archive "$archive" --config "$config"
  "$bin" --quiet derive --archive "$archive" --config "$config"
  for session in $("$bin" inspect "$archive" --json | $py -c 'import json,sys; print("\n".join(s["name"] for s in json.load(sys.stdin)["sessions"]))'); do
    "$bin" --quiet synth --archive "$archive" --session "$session" --every-behavior -o "$dir/synth" --frames 500 --fps 30
  done
}
export -f job
export bin config root mode py

rm -rf "$out" && mkdir -p "$out"
echo "soak: mode $mode, $kills kills"
start=$(date +%s.%N)
job "$out/clean" >"$out/clean.log" 2>&1
clean_s=$(echo "$(date +%s.%N) - $start" | bc)
echo "soak: clean run ${clean_s}s"

survived=0
attempts=0
while [ "$survived" -lt "$kills" ]; do
  attempts=$((attempts + 1))
  # Kill moment: uniform over the clean run's duration (the resumed job is shorter, so
  # later moments sometimes miss; those attempts finish and do not count as kills).
  delay=$(echo "scale=3; $clean_s * $RANDOM / 32768" | bc)
  setsid bash -c 'job "$0"' "$out/killed" >>"$out/killed.log" 2>&1 &
  pid=$!
  sleep "$delay"
  if kill -0 "$pid" 2>/dev/null; then
    kill -KILL -- "-$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    survived=$((survived + 1))
    # After every kill the archive must still open and verify (the last committed state).
    if [ -f "$out/killed/archive.h5" ]; then
      "$bin" --quiet inspect "$out/killed/archive.h5" --verify >/dev/null ||
        { echo "soak: archive damaged after kill $survived"; exit 1; }
    fi
    echo "soak: kill $survived at ${delay}s"
  else
    wait "$pid" || { echo "soak: an unkilled attempt failed (see $out/killed.log)"; exit 1; }
    # Finished before the kill: start over so the next kill hits a job in progress.
    rm -rf "$out/killed"
  fi
  if [ "$attempts" -gt $((kills * 4)) ]; then echo "soak: too many attempts finished before the kill"; exit 1; fi
done

echo "soak: resuming to completion"
job "$out/killed" >>"$out/killed.log" 2>&1

# Same /vocab datasets (values, shapes, types) and same synthesised files, byte for byte.
$py - "$out/clean" "$out/killed" <<'PY'
import hashlib, os, sys
import h5py, numpy as np
clean, killed = sys.argv[1], sys.argv[2]
def datasets(path):
    found = {}
    with h5py.File(os.path.join(path, "archive.h5"), "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                found[name] = (obj.dtype.str, obj.shape, obj[()])
        f["vocab"].visititems(visit)
    return found
a, b = datasets(clean), datasets(killed)
assert a.keys() == b.keys(), f"/vocab datasets differ: {sorted(a.keys() ^ b.keys())}"
for k in a:
    assert a[k][:2] == b[k][:2], f"/vocab/{k}: {a[k][:2]} vs {b[k][:2]}"
    assert np.array_equal(a[k][2], b[k][2]), f"/vocab/{k}: values differ"
def files(path):
    root = os.path.join(path, "synth")
    out = {}
    for d, _, names in os.walk(root):
        for n in names:
            p = os.path.join(d, n)
            out[os.path.relpath(p, root)] = hashlib.sha256(open(p, "rb").read()).hexdigest()
    return out
fa, fb = files(clean), files(killed)
assert fa and fa == fb, f"synthesised files differ: {sorted(set(fa.items()) ^ set(fb.items()))[:6]}"
print(f"soak: equal: {len(a)} /vocab datasets, {len(fa)} synthesised files")
PY
echo "soak: $survived kills survived in $attempts attempts (mode $mode)"
