#!/usr/bin/python3
"""86_01 at 120 Hz and decimated to 30 Hz through the CLI: docs/results.md's frame-rate readings
that no test prints (rates agreement under a given setting, and the KCS threshold scan).

  tests/tools/frame_rate_readings.py readings [--config C] [--set key=value ...]
      segment and derive both rates with the setting; print each rate's behaviors vs actions
      (NMI / ARI, from `motionvocab evaluate --json`) and the two rates' behaviors per 30 Hz
      frame (ARI; 120 Hz frame 4i stands for 30 Hz frame i)
  tests/tools/frame_rate_readings.py thresholds
      KCS thresholds 0.03-0.15 body heights (25, geometric): segments at each rate, and the
      share of boundaries with a partner within one 30 Hz frame at the next threshold

Needs the built binary (build/motionvocab, or MV_BINARY) and python3-h5py, python3-sklearn.
Works in a temporary directory (or MV_WORK).
"""
import argparse, json, os, subprocess, sys, tempfile

import h5py
import numpy as np
from sklearn.metrics import adjusted_rand_score

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.environ.get('MV_BINARY', os.path.join(ROOT, 'build', 'motionvocab'))
SAMPLE = os.path.join(ROOT, 'data', 'sample')


def run(*args):
    r = subprocess.run([BINARY, '--quiet', *args], capture_output=True, text=True)
    if r.returncode:
        sys.exit(f"motionvocab {' '.join(args)}: {r.stderr}")
    return r.stdout


def prepare(work):
    """Archives a120.h5 and a30.h5 of 86_01, and the 30 Hz labels."""
    d30 = os.path.join(work, 'd30')
    os.makedirs(d30, exist_ok=True)
    lines = open(os.path.join(SAMPLE, '86_01.amc')).read().splitlines()
    header, frames = [], []
    for line in lines:
        if line.strip().isdigit():
            frames.append([])
        elif frames:
            frames[-1].append(line)
        else:
            header.append(line)
    with open(os.path.join(d30, '86_01.amc'), 'w') as out:
        out.write('\n'.join(header) + '\n')
        for i, frame in enumerate(frames[::4]):
            out.write(f"{i + 1}\n" + '\n'.join(frame) + '\n')
    with open(os.path.join(SAMPLE, '86_01.labels.csv')) as f, open(os.path.join(work, 'l30.csv'), 'w') as out:
        out.write(next(f))
        for row in f:
            s, a, b, label = row.strip().split(',')
            out.write(f"{s},{int(a) // 4},{int(b) // 4},{label}\n")
    archives = {120: os.path.join(work, 'a120.h5'), 30: os.path.join(work, 'a30.h5')}
    for a in archives.values():
        if os.path.exists(a):
            os.remove(a)
    run('ingest', '--archive', archives[120], '--session', '86_01', '--asf', os.path.join(SAMPLE, '86.asf'),
        os.path.join(SAMPLE, '86_01.amc'))
    run('ingest', '--archive', archives[30], '--session', '86_01', '--asf', os.path.join(SAMPLE, '86.asf'), '--fps', '30',
        os.path.join(d30, '86_01.amc'))
    labels = {120: os.path.join(SAMPLE, '86_01.labels.csv'), 30: os.path.join(work, 'l30.csv')}
    return archives, labels


def frame_behaviors(archive):
    with h5py.File(archive, 'r') as f:
        ranges, behavior = f['vocab/86_01/segment_range'][...], f['vocab/86_01/behavior_of'][...]
    out = np.full(ranges[-1, 1], -1)
    for (start, end), b in zip(ranges, behavior):
        out[start:end] = b
    return out


def boundaries(archive):
    with h5py.File(archive, 'r') as f:
        return np.array([int(s[0]) for s in f['sessions/86_01/streams/86_01/segments'][...]])


def readings(args, archives, labels):
    flags = (['--config', args.config] if args.config else []) + [x for s in args.set for x in ('--set', s)]
    for rate, archive in archives.items():
        run('segment', '--archive', archive, '--force', *flags)
        run('derive', '--archive', archive, '--force', '--set', 'derive.sampling.samples=1', *flags)
        st = json.loads(run('evaluate', '--archive', archive, '--labels', labels[rate], '--json'))[0]['scores'][0]
        b = st['behaviors']
        print(f"{rate} Hz: {st['primitives']['clusters']} primitives, {b['clusters']} behaviors, "
              f"behaviors vs actions NMI {b['nmi']:.3f} ARI {b['ari']:.3f}")
    a, b = frame_behaviors(archives[120]), frame_behaviors(archives[30])
    n = min(len(b), (len(a) + 3) // 4)
    sa, sb = a[::4][:n], b[:n]
    kept = (sa >= 0) & (sb >= 0)
    print(f"the two rates' behaviors per 30 Hz frame: ARI {adjusted_rand_score(sa[kept], sb[kept]):.3f}")


def thresholds(archives):
    def agree(x, y, tolerance):
        near = lambda p, q: np.mean([np.min(np.abs(q - v)) <= tolerance for v in p])
        return min(near(x, y), near(y, x))
    scan = np.geomspace(0.03, 0.15, 25)
    found = {}
    for rate, archive in archives.items():
        found[rate] = []
        for t in scan:
            run('segment', '--archive', archive, '--force', '--set', f'segment.kcs.threshold={t:.5f}')
            found[rate].append(boundaries(archive))
    print('threshold | 120 Hz: segments, agreement with the next | 30 Hz: segments, agreement with the next')
    for i, t in enumerate(scan):
        row = [f"{t:.4f}"]
        for rate, tolerance in ((120, 4), (30, 1)):
            nxt = f"{agree(found[rate][i], found[rate][i + 1], tolerance):.3f}" if i + 1 < len(scan) else '-'
            row.append(f"{len(found[rate][i])} {nxt}")
        print(' | '.join(row))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest='what', required=True)
    r = sub.add_parser('readings')
    r.add_argument('--config')
    r.add_argument('--set', action='append', default=[])
    sub.add_parser('thresholds')
    args = parser.parse_args()
    work = os.environ.get('MV_WORK') or tempfile.mkdtemp(prefix='mv-rates-')
    archives, labels = prepare(work)
    if args.what == 'readings':
        readings(args, archives, labels)
    else:
        thresholds(archives)


if __name__ == '__main__':
    main()
