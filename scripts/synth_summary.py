#!/usr/bin/python3
"""One line per synthesised stream, from the JSON records `motionvocab synth` writes.

  scripts/synth_summary.py DIR [DIR ...]

DIR holds <session>/behavior_<b>.json (synth --every-behavior -o DIR, or run's synth/).
Columns: frames made of frames asked, pieces, how the pieces were chosen, the largest seam
(joint turn RMS per frame) against the capture's 99th percentile, the largest single joint
turn against the capture's, and foot sliding (figure heights per second) against the
capture's. docs/synthesis.md explains each.
"""

import collections
import glob
import json
import os
import sys


def main(directories):
    if not directories:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    rows = []
    for directory in directories:
        for path in sorted(glob.glob(os.path.join(directory, "*", "*.json"))):
            if os.path.basename(path) == "synth.json":
                continue
            with open(path, encoding="utf-8") as f:
                record = json.load(f)
            if "pieces" not in record:
                continue
            reasons = collections.Counter(p.get("reason", "?") for p in record["pieces"])
            seams = record.get("seams", {})
            steps = record.get("steps", {})
            feet = record.get("foot_sliding", {})
            rows.append((
                f"{record['session']}/{os.path.splitext(os.path.basename(path))[0]}",
                f"{record['frames']}/{record['requested_frames']}",
                str(len(record["pieces"])),
                " ".join(f"{k}:{v}" for k, v in sorted(reasons.items())),
                f"{seams.get('max_turn_rms_deg', 0):.1f} ({seams.get('capture_turn_rms_p99_deg', 0):.1f})",
                f"{steps.get('max_turn_deg', 0):.0f} ({steps.get('capture_max_turn_deg', 0):.0f})",
                f"{feet.get('output_heights_per_s', 0):.2f} ({feet.get('capture_heights_per_s', 0):.2f})",
            ))
    header = ("stream", "frames", "pieces", "reasons", "seam deg (capture p99)", "max turn (capture)",
              "feet slide h/s (capture)")
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(len(header))]
    for row in [header] + rows:
        print("  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip())
    short = sum(1 for r in rows if r[1].split("/")[0] != r[1].split("/")[1])
    print(f"{len(rows)} streams, {short} stopped short")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
