#!/usr/bin/python3
"""Per-stage wall times of the newest `motionvocab run` recorded in an archive.

  provenance_stage_times.py ARCHIVE.h5

Reads /runs/<run_id> (io/archive/run_store.hpp): `stages` (names), `stage_seconds`
[session, stage] and the `wall_s` / `report_s` attributes; the group is looked up anywhere
in the file, so the archive's commit layout does not matter. Prints JSON
{"run_id", "wall_s", "stages": {stage: seconds summed over sessions}}. Needs h5py (the
archive is HDF5); used by scripts/bench.sh only when the binary has the `run` command.
"""
import json
import sys

import h5py


def newest_run(f):
    runs = []

    def visit(name, obj):
        if isinstance(obj, h5py.Group) and "stage_seconds" in obj and "stages" in obj:
            runs.append((str(obj.attrs.get("started", "")), name, obj))

    f.visititems(visit)
    if not runs:
        sys.exit(f"{sys.argv[1]}: no run record with stages/stage_seconds")
    return max(runs, key=lambda r: (r[0], r[1]))


def main():
    with h5py.File(sys.argv[1], "r") as f:
        _, name, run = newest_run(f)
        stages = [s.decode() if isinstance(s, bytes) else str(s) for s in run["stages"][()]]
        seconds = run["stage_seconds"][()]
        totals = {stage: float(seconds[:, k].sum()) for k, stage in enumerate(stages)}
        if "report_s" in run.attrs:
            totals["report"] = float(run.attrs["report_s"])
        print(json.dumps({"run_id": name.rsplit("/", 1)[-1], "wall_s": float(run.attrs.get("wall_s", 0.0)),
                          "stages": totals}))


if __name__ == "__main__":
    main()
