#!/usr/bin/python3
"""Quality harness: derive every labelled dev take with one config and score it.

  scripts/quality.py [--config C.yaml] [--set key=value ...] [--label NAME] [--takes A,B]
                     [--work DIR] [--binary PATH] [--jobs N] [-o FILE]
                     [--check [--min-mean-nmi X] [--min-mean-ari X] [--min-take-nmi X]]

Per take (data/dev/manifest.json lists them): a fresh archive, then
  motionvocab --quiet ingest / segment / derive, motionvocab evaluate --baselines --json.
Prints one table (stored vocabulary = "st", plus the spatial and pca baselines under the same
rules) and writes every number to perf/results/quality-<label>.json. docs/quality.md has more.

Exit status: 0 ok, 1 --check failed, 2 a take's command failed or bad usage.
"""

import argparse
import concurrent.futures
import csv
import datetime
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_MANIFEST = os.path.join(REPO, "data", "dev", "manifest.json")


class TakeError(Exception):
    """A step of one take failed; the message names the take and the command."""


def die(message, status=2):
    print(f"quality: {message}", file=sys.stderr)
    sys.exit(status)


def repo_path(path):
    return path if os.path.isabs(path) else os.path.join(REPO, path)


def shown(path):
    """A path relative to the repository when inside it, for messages and JSON."""
    rel = os.path.relpath(path, REPO)
    return path if rel.startswith("..") else rel


def sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


# ---------------------------------------------------------------------------------------------
# Takes


def load_takes(manifest_path):
    try:
        with open(manifest_path) as f:
            manifest = json.load(f)
    except (OSError, ValueError) as e:
        die(f"cannot read manifest {manifest_path}: {e}")
    takes = []
    for entry in manifest.get("takes", []):
        name = entry.get("name")
        if not name:
            die(f"{manifest_path}: a take without a name: {entry}")
        if ("amc" in entry) == ("bvh" in entry):
            die(f"{manifest_path}: take {name}: give exactly one of amc, bvh")
        if "amc" in entry and "asf" not in entry:
            die(f"{manifest_path}: take {name}: an amc take needs asf")
        if "labels" not in entry:
            die(f"{manifest_path}: take {name}: no labels")
        capture = repo_path(entry.get("amc") or entry.get("bvh"))
        take = {
            "name": name,
            "kind": "real",
            "format": "amc" if "amc" in entry else "bvh",
            "capture": capture,
            "asf": repo_path(entry["asf"]) if "asf" in entry else None,
            "labels": repo_path(entry["labels"]),
            "label_session": entry.get("label_session", os.path.splitext(os.path.basename(capture))[0]),
            "fps": float(entry.get("fps", 120)),
            "decimate": int(entry.get("decimate", 1)),
        }
        if take["decimate"] < 1:
            die(f"{manifest_path}: take {name}: decimate must be >= 1")
        for key in ("capture", "asf", "labels"):
            if take[key] and not os.path.isfile(take[key]):
                die(f"{manifest_path}: take {name}: {key} file {shown(take[key])} does not exist")
        takes.append(take)
    generated = manifest.get("generated")
    if generated:
        prefix = generated.get("name_prefix", "gen")
        for i in range(1, int(generated["sessions"]) + 1):
            takes.append({"name": f"{prefix}-{i:02d}", "kind": "generated", "gen_session": f"session_{i:02d}"})
    names = [t["name"] for t in takes]
    if len(set(names)) != len(names):
        die(f"{manifest_path}: take names are not unique: {names}")
    return manifest, takes


def select_takes(takes, spec):
    if not spec:
        return takes
    wanted = [s.strip() for s in spec.split(",") if s.strip()]
    chosen = set()
    for w in wanted:
        if w in ("real", "generated"):
            chosen.update(t["name"] for t in takes if t["kind"] == w)
        elif w in {t["name"] for t in takes}:
            chosen.add(w)
        else:
            die(f"--takes: no take '{w}'; takes are {', '.join(t['name'] for t in takes)} (or real, generated)")
    return [t for t in takes if t["name"] in chosen]


def decimate_amc(src, dst, factor):
    """Keeps frames 0, factor, 2*factor, ... (in file order), renumbered 1..n. Returns n."""
    kept = 0
    index = -1
    keep = False
    with open(src, encoding="latin-1", newline="") as f, open(dst, "w", encoding="latin-1", newline="") as out:
        for line in f:
            stripped = line.strip()
            if stripped.isdigit():
                index += 1
                keep = index % factor == 0
                if keep:
                    kept += 1
                    out.write(f"{kept}" + line[len(line.rstrip("\r\n")):])
            elif index < 0 or keep:
                out.write(line)  # header lines, or joint lines of a kept frame
    if kept == 0:
        raise TakeError(f"{shown(src)}: no frames found (expected lines holding only a frame number)")
    return kept


def decimate_bvh(src, dst, factor):
    with open(src, encoding="latin-1", newline="") as f:
        lines = f.readlines()
    try:
        m = next(i for i, l in enumerate(lines) if l.strip().upper() == "MOTION")
        frames_line, time_line = m + 1, m + 2
        frame_time = float(lines[time_line].split(":", 1)[1])
    except (StopIteration, IndexError, ValueError):
        raise TakeError(f"{shown(src)}: no MOTION / Frames: / Frame Time: block")
    data = [l for l in lines[time_line + 1:] if l.strip()][::factor]
    eol = lines[frames_line][len(lines[frames_line].rstrip("\r\n")):]
    with open(dst, "w", encoding="latin-1", newline="") as out:
        out.writelines(lines[:frames_line])
        out.write(f"Frames: {len(data)}{eol}Frame Time: {frame_time * factor:.9g}{eol}")
        out.writelines(data)
    return len(data)


def read_labels(path):
    with open(path, newline="", encoding="utf-8-sig") as f:
        rows = list(csv.reader(f))
    rows = [r for r in rows if r]
    if not rows or rows[0][:3] != ["session", "start_frame", "end_frame"]:
        raise TakeError(f"{shown(path)}: expected a header session,start_frame,end_frame[,...]")
    return rows[0], rows[1:]


def write_labels(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)


# ---------------------------------------------------------------------------------------------
# Running one take


class Runner:
    def __init__(self, binary, config, sets, timeout):
        self.binary = binary
        self.config = config
        self.sets = sets
        self.timeout = timeout

    def stage_args(self):
        args = []
        if self.config:
            args += ["--config", self.config]
        for s in self.sets:
            args += ["--set", s]
        return args

    def run(self, take, argv, log):
        cmd = [self.binary] + argv
        started = time.monotonic()
        try:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=self.timeout)
        except subprocess.TimeoutExpired:
            raise TakeError(f"take {take['name']}: command timed out after {self.timeout} s:\n  {' '.join(cmd)}")
        except OSError as e:
            raise TakeError(f"take {take['name']}: cannot run {self.binary}: {e}")
        log.append({"command": cmd, "seconds": round(time.monotonic() - started, 3), "exit": p.returncode})
        if p.returncode != 0:
            tail = "\n".join("    " + l for l in (p.stderr.strip().splitlines() or ["(no stderr)"])[-15:])
            raise TakeError(f"take {take['name']}: command failed (exit {p.returncode}):\n  {' '.join(cmd)}\n{tail}")
        return p.stdout

    def take(self, take, work, generated_dir):
        started = time.monotonic()
        d = os.path.join(work, take["name"].replace("/", "_").replace("@", "_at"))
        os.makedirs(d, exist_ok=True)
        archive = os.path.join(d, "archive.h5")
        if os.path.exists(archive):
            os.remove(archive)  # a fresh archive per take, also with --work reused
        log = []

        # Capture (decimated when asked) and its ingest command.
        if take["kind"] == "real":
            capture = take["capture"]
            if take["decimate"] > 1:
                capture = os.path.join(d, os.path.basename(take["capture"]))
                if take["format"] == "amc":
                    decimate_amc(take["capture"], capture, take["decimate"])
                else:
                    decimate_bvh(take["capture"], capture, take["decimate"])
            ingest = ["--quiet", "ingest", "--archive", archive]
            if take["format"] == "amc":
                ingest += ["--asf", take["asf"], "--fps", f"{take['fps']:g}"]
            ingest.append(capture)
        else:
            ingest = ["--quiet", "ingest", "--archive", archive, "--session", take["gen_session"],
                      os.path.join(generated_dir, take["gen_session"])]

        self.run(take, ingest, log)
        self.run(take, ["--quiet", "segment", "--archive", archive] + self.stage_args(), log)
        self.run(take, ["--quiet", "derive", "--archive", archive] + self.stage_args(), log)
        try:
            info = json.loads(self.run(take, ["inspect", "--json", archive], log))
        except ValueError as e:
            raise TakeError(f"take {take['name']}: inspect --json did not print JSON: {e}")
        if len(info["sessions"]) != 1:
            raise TakeError(f"take {take['name']}: expected one session in {archive}, found "
                            f"{[s['name'] for s in info['sessions']]}")
        session = info["sessions"][0]
        streams = [s["name"] for s in session["streams"]]

        # Labels keyed the way evaluate's rows_for_stream matches them: the session name for a
        # single-stream session, session/stream otherwise (io/labels/labels_csv.hpp).
        labels = os.path.join(d, "labels.csv")
        if take["kind"] == "real":
            header, rows = read_labels(take["labels"])
            rows = [r for r in rows if r[0] == take["label_session"]]
            if not rows:
                raise TakeError(f"take {take['name']}: no rows for session '{take['label_session']}' in "
                                f"{shown(take['labels'])}")
            out = []
            for r in rows:
                start, end = int(r[1]), int(r[2])
                if take["decimate"] > 1:
                    # decimated frame i is frame N·i: the first inside [start, end) is ceil(start / N)
                    start, end = -(-start // take["decimate"]), -(-end // take["decimate"])
                if end > start:
                    out.append([session["name"], start, end] + r[3:])
            write_labels(labels, header, out)
        else:
            header, rows = read_labels(os.path.join(generated_dir, "labels.csv"))
            out = []
            for r in rows:
                gen_session, _, stream = r[0].partition("/")
                if gen_session != take["gen_session"]:
                    continue
                if stream not in streams:
                    raise TakeError(f"take {take['name']}: labels name stream '{r[0]}' but the archive's "
                                    f"session {session['name']} has streams {streams}")
                key = session["name"] if len(streams) == 1 else f"{session['name']}/{stream}"
                out.append([key] + r[1:])
            if not out:
                raise TakeError(f"take {take['name']}: no label rows for {take['gen_session']} in the generated labels")
            write_labels(labels, header, out)

        text = self.run(take, ["evaluate", "--archive", archive, "--labels", labels, "--session", session["name"],
                               "--baselines", "--json"], log)
        try:
            evaluation = json.loads(text)
            entry = next(e for e in evaluation if e["session"] == session["name"])
            scores = {s["method"]: s for s in entry["scores"]}
        except (ValueError, StopIteration, KeyError, TypeError) as e:
            raise TakeError(f"take {take['name']}: unexpected evaluate output ({e.__class__.__name__}: {e}):\n"
                            f"  {text[:500]}")
        missing = [m for m in ("st", "spatial", "pca") if m not in scores]
        if missing:
            raise TakeError(f"take {take['name']}: evaluate gave no score for {missing}")

        vocab = read_vocab(archive, session["name"])
        result = {
            "take": take["name"],
            "kind": take["kind"],
            "session": session["name"],
            "streams": streams,
            "fps": session["streams"][0]["fps"],
            "frames": sum(s["frames"] for s in session["streams"]),
            "segments": vocab["segments"] if vocab["segments"] is not None
            else sum(s.get("segments", {}).get("count", 0) for s in session["streams"]),
            "segments_inspect": sum(s.get("segments", {}).get("count", 0) for s in session["streams"]),
            "derive_params_hash": vocab["params_hash"],
            "scores": scores,
            "commands": log,
            "wall_s": round(time.monotonic() - started, 3),
        }
        if take["kind"] == "real":
            result.update({"source": shown(take["capture"]), "labels": shown(take["labels"]),
                           "decimate": take["decimate"]})
        result["_derive_params"] = vocab["params"]
        return result


def read_vocab(archive, session):
    """Segments scored (/vocab/<session>/primitive_of) and the derive parameters the archive stores."""
    out = {"segments": None, "params": None, "params_hash": None}
    try:
        import h5py
    except ImportError:
        return out
    with h5py.File(archive, "r") as f:
        g = f.get(f"vocab/{session}")
        if g is None:
            return out
        if "primitive_of" in g:
            out["segments"] = int(g["primitive_of"].shape[0])
        for key in ("params", "params_hash"):
            if key in g.attrs:
                v = g.attrs[key]
                out[key] = v.decode() if isinstance(v, bytes) else str(v)
    return out


# ---------------------------------------------------------------------------------------------
# Table and summary

COLUMNS = [
    # header, width, key, format (counts: whole numbers per take, one decimal in the mean rows)
    ("take", 10, None, None),
    ("fps", 4, "fps", "{:.0f}"),
    ("frames", 6, "frames", "{:.0f}"),
    ("segs", 5, "segments", "count"),
    ("prims", 5, "primitives", "count"),
    ("behav", 5, "behaviors", "count"),
    ("truth", 5, "classes", "count"),
    ("NMI", 6, "nmi", "{:.3f}"),
    ("ARI", 6, "ari", "{:.3f}"),
    ("pur-ch", 6, "purity_gain", "{:+.3f}"),
    ("spNMI", 6, "spatial_nmi", "{:.3f}"),
    ("spARI", 6, "spatial_ari", "{:.3f}"),
    ("pcaNMI", 6, "pca_nmi", "{:.3f}"),
    ("pcaARI", 6, "pca_ari", "{:.3f}"),
    ("time s", 6, "wall_s", "{:.1f}"),
]
SCORE_KEYS = ["nmi", "ari", "purity_gain", "spatial_nmi", "spatial_ari", "pca_nmi", "pca_ari"]
MEAN_KEYS = ["segments", "primitives", "behaviors", "classes"] + SCORE_KEYS + ["wall_s"]


def row_of(r):
    st, sp, pca = r["scores"]["st"], r["scores"]["spatial"], r["scores"]["pca"]
    return {
        "take": r["take"], "fps": r["fps"], "frames": r["frames"], "segments": r["segments"],
        "primitives": st["primitives"]["clusters"], "behaviors": st["behaviors"]["clusters"],
        "classes": st["behaviors"]["classes"],
        "nmi": st["behaviors"]["nmi"], "ari": st["behaviors"]["ari"],
        "purity_gain": st["primitives"]["purity"] - st["primitives"]["chance_purity"],
        "spatial_nmi": sp["behaviors"]["nmi"], "spatial_ari": sp["behaviors"]["ari"],
        "pca_nmi": pca["behaviors"]["nmi"], "pca_ari": pca["behaviors"]["ari"],
        "wall_s": r["wall_s"],
    }


def aggregate(rows, how, keys):
    if not rows:
        return None
    f = (lambda v: sum(v) / len(v)) if how == "mean" else min
    return {k: f([r[k] for r in rows]) for k in keys}


def format_table(rows, summaries):
    def line(cells):
        return "  ".join(c.rjust(w) if i else c.ljust(w)
                         for i, ((_, w, _, _), c) in enumerate(zip(COLUMNS, cells))).rstrip()

    def cells(r, name, summary=False):
        out = [name]
        for _, _, key, fmt in COLUMNS[1:]:
            if fmt == "count":
                fmt = "{:.1f}" if summary else "{:.0f}"
            out.append(fmt.format(r[key]) if r is not None and key in r and r[key] is not None else "")
        return out

    lines = [line([h for h, _, _, _ in COLUMNS])]
    lines.append("-" * len(lines[0]))
    for r in rows:
        lines.append(line(cells(r, r["take"])))
    if summaries:
        lines.append("-" * len(lines[0]))
        for name, s in summaries:
            lines.append(line(cells(s, name, summary=True)))
    return "\n".join(lines)


def summarise(rows):
    real = [r for r in rows if r["kind"] == "real"]
    gen = [r for r in rows if r["kind"] == "generated"]
    out = {}
    if real:
        out["mean_real"] = aggregate(real, "mean", MEAN_KEYS)
        out["mean_real"]["takes"] = len(real)
        out["min_real"] = aggregate(real, "min", SCORE_KEYS)
        out["min_real"]["takes"] = len(real)
    if gen:
        out["mean_generated"] = aggregate(gen, "mean", MEAN_KEYS)
        out["mean_generated"]["takes"] = len(gen)
    return out


# ---------------------------------------------------------------------------------------------
# Provenance


def machine():
    model = ""
    try:
        with open("/proc/cpuinfo") as f:
            for l in f:
                if l.startswith("model name"):
                    model = l.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        nproc = len(os.sched_getaffinity(0))
    except AttributeError:
        nproc = os.cpu_count()
    return {"cpu": model, "nproc": nproc}


def git_state():
    def git(*a):
        p = subprocess.run(["git", "-C", REPO] + list(a), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        return p.stdout.strip() if p.returncode == 0 else None
    commit = git("rev-parse", "HEAD")
    status = git("status", "--porcelain", "--untracked-files=no")
    return {"commit": commit, "dirty": bool(status) if status is not None else None}


def binary_info(binary):
    p = subprocess.run([binary, "--version"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    st = os.stat(binary)
    return {
        "path": shown(binary),
        "version": p.stdout.strip(),
        "sha256": sha256_file(binary),
        "mtime": datetime.datetime.fromtimestamp(st.st_mtime, datetime.timezone.utc).isoformat(timespec="seconds"),
    }


# ---------------------------------------------------------------------------------------------


def main():
    ap = argparse.ArgumentParser(
        description="Derive every labelled dev take with one config; print a table of behavior and "
                    "primitive scores against the labels (with the spatial and pca baselines) and write JSON.")
    ap.add_argument("--config", help="experiment config (YAML) for segment and derive; default: the shipped defaults")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                    help="config override passed to segment and derive (repeatable)")
    ap.add_argument("--label", default="defaults", help="names the result: perf/results/quality-<label>.json")
    ap.add_argument("-o", "--output", help="result JSON path (overrides --label's)")
    ap.add_argument("--takes", help="comma-separated take names (or real, generated); default all")
    ap.add_argument("--manifest", default=DEFAULT_MANIFEST, help="take list (default data/dev/manifest.json)")
    ap.add_argument("--work", help="work directory to keep (archives, decimated takes, labels); default a temp dir")
    ap.add_argument("--binary", default=os.environ.get("MV_BINARY", os.path.join(REPO, "build", "motionvocab")),
                    help="motionvocab binary (default $MV_BINARY or build/motionvocab)")
    ap.add_argument("--jobs", type=int, default=2, help="takes run in parallel (default 2)")
    ap.add_argument("--timeout", type=float, default=600, help="seconds allowed per command (default 600)")
    ap.add_argument("--check", action="store_true", help="exit 1 unless the real takes meet the --min-* thresholds")
    ap.add_argument("--min-mean-nmi", "--min-nmi", type=float, default=0.0,
                    help="--check: least mean behavior NMI over the real takes (default 0)")
    ap.add_argument("--min-mean-ari", type=float, default=0.0,
                    help="--check: least mean behavior ARI over the real takes (default 0)")
    ap.add_argument("--min-take-nmi", type=float, default=0.0,
                    help="--check: least behavior NMI of any real take (default 0)")
    args = ap.parse_args()

    binary = os.path.abspath(args.binary)
    if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
        die(f"no motionvocab binary at {binary} (build it, or give --binary / $MV_BINARY)")
    config = None
    if args.config:
        config = os.path.abspath(args.config)
        if not os.path.isfile(config):
            die(f"--config {args.config}: no such file")
    for s in args.sets:
        if "=" not in s:
            die(f"--set {s}: expected key.path=value")
    if args.jobs < 1:
        die("--jobs must be >= 1")

    manifest, takes = load_takes(os.path.abspath(args.manifest))
    takes = select_takes(takes, args.takes)
    if not takes:
        die("no takes to run")

    output = os.path.abspath(args.output) if args.output else os.path.join(
        REPO, "perf", "results", f"quality-{args.label.replace('/', '_')}.json")

    keep = args.work is not None
    work = os.path.abspath(args.work) if keep else tempfile.mkdtemp(prefix="mv-quality-")
    os.makedirs(work, exist_ok=True)
    runner = Runner(binary, config, args.sets, args.timeout)
    started = time.monotonic()
    date = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")

    failures = []
    results = {}
    generated_dir = None
    try:
        # The config and --set checked once, before any take (one message instead of one per take).
        if config or args.sets:
            check_config = config
            if not check_config:
                check_config = os.path.join(work, "empty-config.yaml")
                open(check_config, "w").close()
            cmd = [binary, "config", "--check", check_config] + [a for s in args.sets for a in ("--set", s)]
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if p.returncode != 0:
                failures.append(f"config check failed (exit {p.returncode}):\n  {' '.join(cmd)}\n    "
                                + "\n    ".join(p.stdout.strip().splitlines()))

        if not failures and any(t["kind"] == "generated" for t in takes):
            g = manifest["generated"]
            generated_dir = os.path.join(work, "generated")
            if os.path.isdir(generated_dir):
                shutil.rmtree(generated_dir)
            argv = ["--quiet", "generate", "--out", generated_dir, "--sessions", str(g["sessions"]),
                    "--minutes", f"{g['minutes']:g}", "--seed", str(g["seed"])]
            if "fps" in g:
                argv += ["--fps", f"{g['fps']:g}"]
            try:
                runner.run({"name": "(generated capture)"}, argv, [])
            except TakeError as e:
                failures.append(str(e))

        if not failures:
            with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
                futures = {pool.submit(runner.take, t, work, generated_dir): t for t in takes}
                for fut in concurrent.futures.as_completed(futures):
                    t = futures[fut]
                    try:
                        results[t["name"]] = fut.result()
                        print(f"  {t['name']:<10} {results[t['name']]['wall_s']:5.1f} s", file=sys.stderr)
                    except TakeError as e:
                        failures.append(str(e))
                        for other in futures:
                            other.cancel()
                    except Exception as e:  # a bug here, or an unreadable archive: still name the take
                        failures.append(f"take {t['name']}: {e.__class__.__name__}: {e}")
                        for other in futures:
                            other.cancel()
    finally:
        if not keep and not failures:
            shutil.rmtree(work, ignore_errors=True)

    if failures:
        order = {f"take {t['name']}:": i for i, t in enumerate(takes)}
        failures.sort(key=lambda f: next((i for k, i in order.items() if f.startswith(k)), -1))
        for f in failures:
            print(f"quality: {f}", file=sys.stderr)
        print(f"quality: FAILED; work files kept in {work}", file=sys.stderr)
        sys.exit(2)

    total = time.monotonic() - started
    ordered = [results[t["name"]] for t in takes]
    rows = []
    for r in ordered:
        row = row_of(r)
        row["kind"] = r["kind"]
        rows.append(row)
    summary = summarise(rows)
    names = {"mean_real": "mean real", "mean_generated": "mean gen", "min_real": "min real"}
    table = format_table(rows, [(names[k], summary[k]) for k in ("mean_real", "mean_generated", "min_real") if k in summary])

    m = machine()
    derive_params = next((r["_derive_params"] for r in ordered if r["_derive_params"]), None)
    hashes = sorted({r["derive_params_hash"] for r in ordered if r["derive_params_hash"]})
    for r in ordered:
        del r["_derive_params"]

    cfg_text = None
    if config:
        with open(config) as f:
            cfg_text = f.read()
    print(f"quality: label {args.label}; config {shown(config) if config else '(defaults)'}"
          + (f"; set {' '.join(args.sets)}" if args.sets else ""))
    print(f"machine: {m['cpu']}, {m['nproc']} cores; {date}; jobs {args.jobs}")
    print("behaviors: frame NMI/ARI of the stored vocabulary (st) and of the spatial/pca baselines against "
          "the labels; pur-ch: primitive purity - chance purity")
    print(table)

    checks = []
    if args.check:
        real = summary.get("mean_real")
        if real is None:
            die("--check needs at least one real take", status=2)
        checks = [
            ("mean real-take behavior NMI", summary["mean_real"]["nmi"], args.min_mean_nmi),
            ("mean real-take behavior ARI", summary["mean_real"]["ari"], args.min_mean_ari),
            ("least real-take behavior NMI", summary["min_real"]["nmi"], args.min_take_nmi),
        ]
    print(f"total wall time {total:.1f} s")

    result = {
        "label": args.label,
        "date": date,
        "machine": m,
        "jobs": args.jobs,
        "git": git_state(),
        "binary": binary_info(binary),
        "config": {"path": shown(config) if config else None, "sha256": sha256_file(config) if config else None,
                   "text": cfg_text},
        "sets": args.sets,
        "derive_params": derive_params,
        "derive_params_hashes": hashes,
        "manifest": shown(os.path.abspath(args.manifest)),
        "generated": manifest.get("generated") if generated_dir else None,
        "takes": ordered,
        "rows": rows,
        "summary": summary,
        "total_wall_s": round(total, 3),
        "table": table,
    }
    if args.check:
        result["check"] = [{"what": w, "value": v, "min": t, "pass": v >= t} for w, v, t in checks]
    os.makedirs(os.path.dirname(output), exist_ok=True)
    with open(output, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    print(f"wrote {shown(output)}")
    if keep:
        print(f"work files in {shown(work)}")

    if args.check:
        failed = False
        for w, v, t in checks:
            ok = v >= t
            failed |= not ok
            print(f"check: {w} {v:.3f} {'>=' if ok else '<'} {t:g}: {'ok' if ok else 'FAIL'}")
        if failed:
            sys.exit(1)


if __name__ == "__main__":
    main()
