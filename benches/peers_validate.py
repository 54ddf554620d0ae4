"""numpy timing of the five Billings-Voon correlation tests at N = 100 000, L = 20: the peer of
``sysid/benches/validate.rs`` (``validate_correlation_1e5/five_tests_L20``).

Two numpy versions of the same estimator (means removed over the whole record, one global
normalisation per test):

- ``reference``: ``five_tests`` of ``tests/python/test_peers_correlation.py`` (the numpy
  implementation the peer test compares the runner with): one ``np.dot`` per lag;
- ``correlate``: the central part of every test (the 2L + 1 lags over the samples where all
  of them overlap) by one ``np.correlate(..., "valid")``, the few end pairs added apart.

Both start from the raw ``u`` and ``e`` arrays and include the derived signals, as the Rust
function does. The signals follow the Rust benchmark: a 900 / 1050 count PRBS and a coloured
residual. ``reference`` is timed with OpenBLAS's default thread count and, when threadpoolctl
is installed, again on 1 and on 2 BLAS threads (``reference_blas_threads_s``). Prints the
medians and, with ``--json PATH``, writes them in seconds with the versions, the BLAS, the
machine and its load average at the start and the end (read by ``benches/report_identify.py``).

    .venv/bin/python benches/peers_validate.py [--repeat 21] [--json OUT.json]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from report import load_average, machine  # noqa: E402  (benches/ is on sys.path)

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from test_peers_correlation import five_tests  # noqa: E402

N = 100_000
LAGS = 20


def correlate(u: np.ndarray, e: np.ndarray, lags: int = LAGS) -> dict[str, np.ndarray]:
    """The five tests with one ``np.correlate`` per test."""
    up = u - u.mean()
    ep = e - e.mean()
    u2 = up * up - np.mean(up * up)
    e2 = ep * ep - np.mean(ep * ep)
    eu = ep * up - np.mean(ep * up)
    n = len(e)

    def sym(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        # r(s) = sum_t a(t - s) b(t), s = -L..L; the inner part by one gemv, the ends apart.
        # np.correlate(a, v, "valid")[j] = sum_k a[k + j] v[k], v = b[L : n - L]: t = k + L,
        # t - s = k + j, so j = L - s.
        core = np.correlate(a, b[lags : n - lags], "valid")
        out = core[::-1].copy()  # index s + L
        for s in range(-lags, lags + 1):
            # add the pairs the central window left out (t < L or t >= n - L)
            lo, hi = max(0, s), min(n, n + s)
            for t in list(range(lo, min(lags, hi))) + list(range(max(n - lags, lo), hi)):
                out[s + lags] += a[t - s] * b[t]
        return out / np.sqrt(np.dot(a, a) * np.dot(b, b))

    ee = sym(ep, ep)
    eeu_full = sym(eu, ep)
    # phi_eeu(tau) = shift 1 + tau; the symmetric helper stops at shift L, add shift L + 1.
    last = np.dot(eu[: n - lags - 1], ep[lags + 1 :]) / np.sqrt(np.dot(eu, eu) * np.dot(ep, ep))
    eeu = np.append(eeu_full[lags + 1 :], last)
    return {
        "phi_ee": ee,
        "phi_ue": sym(up, ep),
        "phi_u2e": sym(u2, ep),
        "phi_u2e2": sym(u2, e2),
        "phi_eeu": eeu,
    }


def signals() -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(20240611)
    u = np.where(rng.random(N) < 0.5, 900.0, 1050.0)
    w = rng.standard_normal(N)
    e = w.copy()
    e[1:] += 0.2 * w[:-1]
    return u, e


def blas_info() -> tuple[dict | None, object]:
    """numpy's BLAS (threadpoolctl's description) and threadpoolctl's ``threadpool_limits``,
    or (None, None) without threadpoolctl."""
    try:
        from threadpoolctl import threadpool_info, threadpool_limits
    except ImportError:
        return None, None
    blas = next((i for i in threadpool_info() if i.get("user_api") == "blas"), None)
    if blas is None:
        return None, None
    keep = ("internal_api", "version", "num_threads", "threading_layer", "architecture")
    return {k: blas.get(k) for k in keep}, threadpool_limits


def median_time(f, repeat: int) -> float:
    f()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=21)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    load_start = load_average()
    u, e = signals()
    ref = five_tests(u, e)
    fast = correlate(u, e)
    worst = max(float(np.max(np.abs(ref[k][1] - fast[k]))) for k in ref)
    assert worst < 1e-12, f"the two numpy versions differ by {worst:.3e}"
    result = {
        "n": N,
        "lags": LAGS,
        "numpy": np.__version__,
        "python": sys.version.split()[0],
        "reference_s": median_time(lambda: five_tests(u, e), args.repeat),
        "correlate_s": median_time(lambda: correlate(u, e), args.repeat),
        "max_difference": worst,
    }
    blas, limits = blas_info()
    if limits is not None:
        by_threads = {}
        for threads in (1, 2):
            with limits(limits=threads, user_api="blas"):
                by_threads[str(threads)] = median_time(lambda: five_tests(u, e), args.repeat)
        result["reference_blas_threads_s"] = by_threads
    result.update(
        {
            "repeat": args.repeat,
            "blas": blas,  # num_threads: the default, used by reference_s and correlate_s
            **machine(load_start),
        }
    )
    for key in ("reference_s", "correlate_s"):
        print(f"{key[:-2]:>10}: {result[key] * 1e3:8.3f} ms (median of {args.repeat})")
    for threads, t in result.get("reference_blas_threads_s", {}).items():
        print(f"{'reference':>10}: {t * 1e3:8.3f} ms (median of {args.repeat}, {threads} BLAS thread(s))")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
