#!/usr/bin/python3
"""The scikit-learn side of perf/peers/isomap_vs_sklearn.sh.

  generate --n N --out PREFIX   writes PREFIX.npy (for scikit-learn) and PREFIX.h5:/points (for
                                motionvocab), the same float64 values: N "segments" of
                                100 frames x 27 DOFs = 2700 dimensions, smooth functions of
                                three latent parameters plus a little noise (a 3-manifold, so a
                                k = 8 graph is connected, as motion segments of one activity).
  fit --input X.npy --k K --dims D --embedding OUT.npy
                                Isomap(n_neighbors=K, n_components=D).fit as a user would run
                                it (default eigen solver, numpy's BLAS); prints JSON with the
                                fit time, peak RSS and the BLAS numpy used.
  compare A.csv B.npy           max |Procrustes(A) - B| / extent(B), printed as JSON.
"""
import argparse
import json
import resource
import sys
import time

import numpy as np


def generate(args):
    import h5py

    rng = np.random.default_rng(args.seed)
    frames, dofs = 100, 27
    latent = rng.uniform(0.0, 1.0, size=(args.n, 3))
    # Each DOF follows a smooth trajectory over the segment; the latent parameters change its
    # phase, amplitude and offset (like speed, extent and posture of one kind of movement).
    t = np.linspace(0.0, 1.0, frames)[:, None]                 # frames x 1
    freq = rng.uniform(0.5, 2.0, size=(1, dofs))
    base_phase = rng.uniform(0.0, 2 * np.pi, size=(1, dofs))
    w = rng.normal(0.0, 1.0, size=(3, 3, dofs))
    points = np.empty((args.n, frames * dofs))
    for start in range(0, args.n, 1000):
        z = latent[start:start + 1000]                             # b x 3
        phase = base_phase + 2.0 * z @ w[0]                        # b x dofs
        amplitude = 20.0 + 10.0 * np.tanh(z @ w[1])
        offset = 15.0 * np.sin(z @ w[2])
        x = amplitude[:, None, :] * np.sin(2 * np.pi * freq * t[None] + phase[:, None, :])
        x += offset[:, None, :]
        points[start:start + 1000] = x.reshape(len(z), -1)
    points += rng.normal(0.0, 0.05, size=points.shape)
    np.save(args.out + ".npy", points)
    with h5py.File(args.out + ".h5", "w") as f:
        f.create_dataset("points", data=points)


def blas_info():
    try:
        from threadpoolctl import threadpool_info
        info = [i for i in threadpool_info() if i.get("user_api") == "blas"]
        if info:
            i = info[0]
            return f"{i.get('internal_api')} {i.get('version')} ({i.get('threading_layer')}, {i.get('num_threads')} threads)"
    except ImportError:
        pass
    return "reference BLAS (no threadpool-aware BLAS found)"


def fit(args):
    from sklearn import __version__ as sklearn_version
    from sklearn.manifold import Isomap

    load_start = time.perf_counter()
    points = np.load(args.input)
    load_s = time.perf_counter() - load_start
    model = Isomap(n_neighbors=args.k, n_components=args.dims)
    start = time.perf_counter()
    embedding = model.fit_transform(points)
    fit_s = time.perf_counter() - start
    if args.embedding:
        np.save(args.embedding, embedding)
    print(json.dumps({
        "sklearn": sklearn_version,
        "numpy": np.__version__,
        "blas": blas_info(),
        "n": points.shape[0],
        "dims_in": points.shape[1],
        "load_s": load_s,
        "fit_s": fit_s,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }))


def compare(args):
    a = np.loadtxt(args.ours, delimiter=",", ndmin=2)
    b = np.load(args.reference)
    u, _, vt = np.linalg.svd(a.T @ b)
    aligned = a @ (u @ vt)
    extent = (b.max(axis=0) - b.min(axis=0)).max()
    print(json.dumps({"max_abs_difference_over_extent": float(np.abs(aligned - b).max() / extent)}))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    g = sub.add_parser("generate")
    g.add_argument("--n", type=int, required=True)
    g.add_argument("--out", required=True)
    g.add_argument("--seed", type=int, default=4)
    g.set_defaults(run=generate)
    f = sub.add_parser("fit")
    f.add_argument("--input", required=True)
    f.add_argument("--k", type=int, default=8)
    f.add_argument("--dims", type=int, default=2)
    f.add_argument("--embedding", default="")
    f.set_defaults(run=fit)
    c = sub.add_parser("compare")
    c.add_argument("ours")
    c.add_argument("reference")
    c.set_defaults(run=compare)
    args = parser.parse_args()
    args.run(args)


if __name__ == "__main__":
    sys.exit(main())
