#!/usr/bin/python3
"""Reference embeddings from scikit-learn's Isomap for tests/unit/manifold/sklearn_agreement_test.

Writes, for every case, <case>.points.csv (input, one point per row), <case>.sklearn.csv
(Isomap(n_neighbors=k, n_components=dims, path_method="D", eigen_solver="dense").fit_transform)
and cases.csv (case,k,dims,join_components) into the output directory.

Run with Debian's interpreter, which has python3-sklearn (a pyenv `python3` may not):
    /usr/bin/python3 tests/tools/make_isomap_fixtures.py [--out tests/data/isomap]
Exit status 77 when scikit-learn is missing (the live test then skips).
"""
import argparse
import os
import sys
import warnings

try:
    import numpy as np
    import sklearn
    from sklearn.datasets import make_s_curve, make_swiss_roll
    from sklearn.manifold import Isomap
except ImportError as error:  # pragma: no cover
    print(f"scikit-learn not available: {error}", file=sys.stderr)
    sys.exit(77)


def high_dimensional_sheet(n, dims, seed):
    """A curved 2-D sheet in `dims` dimensions: smooth random features of (u, v)."""
    rng = np.random.default_rng(seed)
    uv = rng.uniform(0.0, 1.0, size=(n, 2)) * np.array([3.0, 1.0])
    frequencies = rng.normal(0.0, 1.0, size=(2, dims))
    phases = rng.uniform(0.0, 2 * np.pi, size=dims)
    return np.sin(uv @ frequencies + phases)


def two_clouds(n, seed):
    rng = np.random.default_rng(seed)
    a = rng.normal(0.0, 1.0, size=(n // 2, 5)) * np.array([3.0, 1.0, 0.5, 0.3, 0.2])
    b = rng.normal(0.0, 1.0, size=(n - n // 2, 5)) * np.array([1.0, 2.0, 0.5, 0.3, 0.2])
    b[:, 0] += 20.0
    return np.vstack([a, b])


def cases():
    yield "s_curve", make_s_curve(n_samples=400, noise=0.02, random_state=0)[0], 10, 2, 0
    yield "swiss_roll", make_swiss_roll(n_samples=500, noise=0.05, random_state=1)[0], 8, 2, 0
    yield "sheet_40d", high_dimensional_sheet(250, 40, 2), 7, 3, 0
    # Disconnected at k = 5: scikit-learn joins the components by their shortest link.
    yield "two_clouds", two_clouds(240, 3), 5, 2, 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--out", default=os.path.join(here, "..", "data", "isomap"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    lines = ["# case,k,dims,join_components  (scikit-learn %s)" % sklearn.__version__]
    for name, points, k, dims, join in cases():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the disconnected-graph warning is expected
            model = Isomap(n_neighbors=k, n_components=dims, path_method="D",
                           eigen_solver="dense")
            embedding = model.fit_transform(points)
        values = model.kernel_pca_.eigenvalues_
        print(f"{name}: {points.shape[0]} points, {points.shape[1]}-D, k={k}, "
              f"eigenvalues {values}", file=sys.stderr)
        np.savetxt(os.path.join(args.out, f"{name}.points.csv"), points, delimiter=",",
                   fmt="%.17g")
        np.savetxt(os.path.join(args.out, f"{name}.sklearn.csv"), embedding, delimiter=",",
                   fmt="%.17g")
        lines.append(f"{name},{k},{dims},{join}")
    with open(os.path.join(args.out, "cases.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
