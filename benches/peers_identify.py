"""numpy peers of sysid/benches/identify.rs: the same problems, timed in the same session.

- ``lstsq/N``: ``numpy.linalg.lstsq`` (LAPACK gelsd, SVD-based) on the ARX(2, 3, 1) regression
  (p = 5) of N = 1e3, 1e4, 1e5, 1e6 samples of the same kind of data as the Rust benchmark (a
  2nd-order system driven by a PRBS holding each level 1..4 samples, with noise); the
  regression matrix is built before the clock starts (``lstsq`` alone) and, separately,
  ``build+lstsq`` includes building it with numpy slicing (what ``arx::fit`` does in Rust).
- ``rls_textbook_numpy/n``: one RLS update written with numpy array operations (``P @ x``,
  ``np.outer``), the textbook form, per update, n = 5, 11, 21, 35.
- ``rls_ud_python/n``: one update of the UD (Bierman) form in plain Python (the loop of
  ``tests/python/test_peers_arx_rls.py``, the runner's algorithm), per update.

Medians of repeated runs after one warm-up run. OpenBLAS runs on one thread
(``OPENBLAS_NUM_THREADS=1`` unless set otherwise), like the Rust code. Prints a table and,
with ``--json PATH``, writes the medians in seconds (``results``) with the runs, and the
versions, the machine and its load average at the start and the end (``meta``), read by
``benches/report_identify.py``.
Run with the project's venv: ``.venv/bin/python benches/peers_identify.py --json out.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402  (after the thread setting, which numpy reads on import)
from report import load_average, machine  # noqa: E402  (benches/ is on sys.path)

SIZES = (1_000, 10_000, 100_000, 1_000_000)
RLS_SIZES = ((2, 3), (5, 6), (10, 11), (17, 18))
LAMBDA = 0.95
DELTA = 1000.0


def data(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """y(t) = 1.5 y(t-1) - 0.7 y(t-2) + u(t-1) + 0.5 u(t-2) + e(t), u a PRBS in {-1, 1}."""
    rng = np.random.default_rng(seed)
    holds = rng.integers(1, 5, size=n)
    levels = np.where(rng.random(n) < 0.5, -1.0, 1.0)
    u = np.repeat(levels, holds)[:n]
    e = 0.1 * (rng.random(n) - 0.5)
    y = np.zeros(n)
    for t in range(2, n):
        y[t] = 1.5 * y[t - 1] - 0.7 * y[t - 2] + u[t - 1] + 0.5 * u[t - 2] + e[t]
    return u, y


def build(u: np.ndarray, y: np.ndarray, na: int, nb: int, nk: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Rows [-y(t-1) .. -y(t-na), u(t-nk) .. u(t-nk-nb+1)], t = lag .. n-1 (numpy slicing)."""
    lag = max(na, nk + nb - 1)
    n = len(y)
    cols = [-y[lag - i : n - i] for i in range(1, na + 1)]
    cols += [u[lag - nk - j : n - nk - j] for j in range(nb)]
    return np.column_stack(cols), y[lag:]


def median_time(fn, runs: int) -> float:
    """Median wall time of `runs` calls after one warm-up call (seconds)."""
    fn()
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def rls_textbook(x: np.ndarray, y: np.ndarray) -> None:
    """The textbook update with numpy array operations."""
    n = x.shape[1]
    theta, p = np.zeros(n), DELTA * np.eye(n)
    for xt, yt in zip(x, y):
        px = p @ xt
        k = px / (LAMBDA + xt @ px)
        theta = theta + k * (yt - xt @ theta)
        p = (p - np.outer(k, xt @ p)) / LAMBDA


def rls_ud(x: np.ndarray, y: np.ndarray) -> None:
    """The UD update in plain Python (the runner's algorithm, as in the peer test)."""
    n = x.shape[1]
    theta = [0.0] * n
    u = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    d = [DELTA] * n
    inv_lam = 1.0 / LAMBDA
    for row, yt in zip(x.tolist(), y.tolist()):
        e = yt
        for t_i, x_i in zip(theta, row):
            e -= t_i * x_i
        f, g = [0.0] * n, [0.0] * n
        for j in range(n):
            fj = row[j]
            for i in range(j):
                fj += u[i][j] * row[i]
            f[j] = fj
            g[j] = d[j] * fj
        alphas = [LAMBDA]
        for j in range(n):
            alphas.append(alphas[j] + f[j] * g[j])
        inv = [inv_lam] + [1.0 / alphas[j] for j in range(1, n + 1)]
        k = [0.0] * n
        for j in range(n):
            d[j] *= alphas[j] * inv[j + 1] * inv_lam
            mu = -f[j] * inv[j]
            for i in range(j):
                old = u[i][j]
                u[i][j] = old + k[i] * mu
                k[i] += old * g[j]
            k[j] = g[j]
        s = e * inv[n]
        theta = [t_i + k_i * s for t_i, k_i in zip(theta, k)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="write the medians here")
    args = parser.parse_args()
    results: dict[str, dict] = {}
    load_start = load_average()
    for n in SIZES:
        u, y = data(n, 1)
        x, target = build(u, y, 2, 3)
        runs = 21 if n <= 100_000 else 7
        solve = median_time(lambda: np.linalg.lstsq(x, target, rcond=None), runs)
        both = median_time(lambda: np.linalg.lstsq(*build(u, y, 2, 3), rcond=None), runs)
        results[f"lstsq/{n}"] = {"median_s": solve, "runs": runs}
        results[f"build+lstsq/{n}"] = {"median_s": both, "runs": runs}
    for na, nb in RLS_SIZES:
        n = na + nb
        u, y = data(2000 + na + nb, 2)
        x, target = build(u, y, na, nb)
        updates = 1000 if n <= 11 else 300
        x, target = x[:updates], target[:updates]
        tb = median_time(lambda: rls_textbook(x, target), 11) / updates
        ud = median_time(lambda: rls_ud(x, target), 11) / updates
        results[f"rls_textbook_numpy/{n}"] = {"median_s": tb, "per": "update", "runs": 11, "updates": updates}
        results[f"rls_ud_python/{n}"] = {"median_s": ud, "per": "update", "runs": 11, "updates": updates}
    meta = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "openblas_threads": os.environ.get("OPENBLAS_NUM_THREADS"),
        **machine(load_start),
    }
    for name, r in results.items():
        print(f"{name:28s} {r['median_s'] * 1e6:14.3f} us")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"meta": meta, "results": results}, fh, indent=1)


if __name__ == "__main__":
    main()
