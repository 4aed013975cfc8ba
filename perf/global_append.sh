#!/usr/bin/env bash
# Appending a session to a global vocabulary (issue #9's "≤ 10 % of a full recompute"), end
# to end through the CLI, not CI. A generated archive of SESSIONS sessions (MINUTES each, 120
# Hz) gets its global vocabulary with global.incremental on (a full derive that keeps the
# primitive pass's geodesics), then one more session of the same length is appended and
# segmented, and `derive --global` runs again: timed, against a full recompute of the same
# archive (a copy, global.incremental off: the peer). Both results are compared.
#
#   perf/global_append.sh [BUILD_DIR] [OUT_DIR]      # default 100 sessions x 1.2 min (2 h), +1 %
#   SESSIONS=20 MINUTES=1 perf/global_append.sh       # a quick look
#
# Writes OUT_DIR/global_append.json and prints it.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
out=${2:-$here/../out/global_append}
sessions=${SESSIONS:-100}
minutes=${MINUTES:-1.2}
bin="$build/motionvocab"
mkdir -p "$out"
capture=$out/capture
if [ ! -f "$capture/.complete-$sessions-$minutes" ]; then
  rm -rf "$capture"
  "$bin" --quiet generate --out "$capture" --sessions $((sessions + 1)) --minutes "$minutes" --fps 120 --seed 1
  touch "$capture/.complete-$sessions-$minutes"
fi
mapfile -t dirs < <(find "$capture" -mindepth 1 -maxdepth 1 -type d | sort)
archive=$out/archive.h5
rm -f "$archive" "$archive".* "$out"/full.h5*
for ((i = 0; i < sessions; i++)); do
  "$bin" --quiet ingest --archive "$archive" --session "$(basename "${dirs[$i]}")" "${dirs[$i]}"
done
"$bin" --quiet segment --archive "$archive"

# seconds LOG COMMAND...: wall seconds; the command's log (with the primitive pass's own time) in OUT_DIR/LOG.
seconds() { local log=$1; shift; /usr/bin/time -f %e -o "$out/time" "$@" >"$out/$log" 2>&1; cat "$out/time"; }
keep=(--set global.incremental=true)
first=$(seconds first.log "$bin" derive --archive "$archive" --global "${keep[@]}")
last=${dirs[$sessions]}
"$bin" --quiet ingest --archive "$archive" --session "$(basename "$last")" "$last"
"$bin" --quiet segment --archive "$archive"
cp "$archive" "$out/full.h5"
append=$(seconds append.log "$bin" derive --archive "$archive" --global "${keep[@]}")
full=$(seconds full.log "$bin" derive --archive "$out/full.h5" --global)

# The primitive pass's own time, from the line the derive logs for it ("... (2.02 s)").
pass_seconds() { sed -n 's/.*global primitive pass .*(\([0-9.]*\) s)$/\1/p' "$out/$1" | tail -1; }
/usr/bin/python3 - "$archive" "$out/full.h5" "$first" "$append" "$full" "$sessions" "$minutes" "$(nproc)" \
  "$(cut -d' ' -f1-3 /proc/loadavg)" "$(pass_seconds first.log)" "$(pass_seconds append.log)" \
  > "$out/global_append.json" <<'PY'
import json, sys, h5py, numpy as np
from sklearn.metrics import adjusted_rand_score
path, full_path, first, append, full, sessions, minutes, cores, load, first_pass, append_pass = sys.argv[1:]
def text(v): return v.decode() if isinstance(v, bytes) else str(v)
with h5py.File(path, "r") as a, h5py.File(full_path, "r") as b:
    ga, gb = a["vocab/_global"], b["vocab/_global"]
    ya, yb = ga["embedding1"][()], gb["embedding1"][()]
    summary = json.loads(text(ga["summary"][()])) if "summary" in ga else {}
    print(json.dumps({
        "sessions_before": int(sessions), "sessions_appended": 1, "minutes_per_session": float(minutes),
        "segments": int(ya.shape[0]), "update": text(ga.attrs["primitive_update"]),
        "first_derive_s": float(first), "append_derive_s": float(append), "full_recompute_s": float(full),
        "first_primitive_pass_s": float(first_pass), "append_primitive_pass_s": float(append_pass),
        "append_fraction_of_full": float(append) / float(full),
        "embedding_relative_difference": float(np.linalg.norm(ya - yb) / np.linalg.norm(yb)),
        "primitive_labels_ari": float(adjusted_rand_score(gb["primitive_of"][()], ga["primitive_of"][()])),
        "behavior_labels_ari": float(adjusted_rand_score(gb["behavior_of"][()], ga["behavior_of"][()])),
        "cores": int(cores), "load_average": load,
    }, indent=2))
PY
cat "$out/global_append.json"
