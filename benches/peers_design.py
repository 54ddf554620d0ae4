"""Python peers of design/benches/design.rs: the same two designs, timed in the same session.

For the medium region's ARX(2,2,1) model (10 ms) and a third-order model with three B
coefficients and two samples of delay (50 ms), with the dominant pair wn = 4 rad/s, zeta = 0.9
and two auxiliary poles at 0.8, T = S(1):

- ``sylvester``: the Diophantine equation ``A (1 - q^-1) R' + q^-nk B S = P`` solved as the
  Rust code does, in numpy: P from the poles (``np.poly``), the Sylvester matrix built with
  column scaling, ``numpy.linalg.svd`` for the rank and ``numpy.linalg.lstsq`` for the
  solution (python-control has no polynomial Diophantine solver);
- ``margins_poly``: ``control.stability_margins(L, returnall=True, method="poly")`` on the
  loop (gain, phase and stability margins from polynomial roots);
- ``margins_2048``: python-control's frequency response of L on 2048 frequencies
  (``L(exp(i w Ts))``, vectorised) and the modulus margin and sensitivity peaks from it with
  numpy, then ``stability_margins`` for the crossings: the same figures as the Rust
  ``analyse`` (which refines between grid points);
- ``design_and_margins_2048``: ``sylvester`` and ``margins_2048`` together, what the Rust
  ``design_and_margins_2048`` does.

Medians of repeated runs after one warm-up run. Prints a table and, with ``--json PATH``,
writes the medians in seconds (``results``), the runs, the versions and the machine
(``meta``), read by ``benches/report_design.py``.
Run with the project's venv: ``.venv/bin/python benches/peers_design.py --json out.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import control  # noqa: E402
import numpy as np  # noqa: E402
from report import load_average, machine  # noqa: E402  (benches/ is on sys.path)

GRID = 2048
MODELS = {
    "arx221": dict(a=[-1.774097, 0.7780964], b=[-7.859140e-4, 4.149995e-3], nk=1, ts=0.01),
    "arx332_nk2": dict(a=[-2.2, 1.6, -0.38], b=[0.01, 0.02, -0.004], nk=2, ts=0.05),
}
WN, ZETA, AUX = 4.0, 0.9, (0.8, 0.8)


def desired(ts: float) -> np.ndarray:
    s = -ZETA * WN + 1j * WN * np.sqrt(1.0 - ZETA * ZETA)
    return np.real(np.poly([np.exp(s * ts), np.exp(np.conj(s) * ts), *AUX]))


def sylvester(m: dict) -> tuple[np.ndarray, np.ndarray]:
    """R' and S of the pole placement (coefficients from q^0)."""
    a = np.convolve(np.concatenate([[1.0], m["a"]]), [1.0, -1.0])
    b = np.concatenate([np.zeros(m["nk"]), m["b"]])
    p = desired(m["ts"])
    na, nb, npd = len(a) - 1, len(b) - 1, len(p) - 1
    ns, nr = na - 1, max(nb - 1, npd - na)
    n = nr + ns + 2
    ka, kb = np.max(np.abs(a)), np.max(np.abs(b))
    mat = np.zeros((n, n))
    for j in range(nr + 1):
        mat[j : j + na + 1, j] = a / ka
    for j in range(ns + 1):
        rows = min(nb + 1, n - j)
        mat[j : j + rows, nr + 1 + j] = b[:rows] / kb
    rhs = np.zeros(n)
    rhs[: npd + 1] = p
    sv = np.linalg.svd(mat, compute_uv=False)
    assert sv[-1] > 1e-11 * sv[0], "not coprime"
    x = np.linalg.lstsq(mat, rhs, rcond=None)[0]
    return x[: nr + 1] / ka, x[nr + 1 :] / kb


def loop(m: dict, r_prime: np.ndarray, s: np.ndarray) -> tuple[control.TransferFunction, np.ndarray, np.ndarray, np.ndarray]:
    a = np.concatenate([[1.0], m["a"]])
    bd = np.concatenate([np.zeros(m["nk"]), m["b"]])
    num = np.convolve(bd, s)
    den = np.convolve(np.convolve(a, [1.0, -1.0]), r_prime)
    a_s = np.convolve(a, s)
    n = max(len(num), len(den), len(a_s))
    pad = lambda x: np.pad(x, (0, n - len(x)))  # noqa: E731
    return control.tf(pad(num), pad(den), m["ts"]), pad(num), pad(den), pad(a_s)


def margins_poly(m: dict, r_prime: np.ndarray, s: np.ndarray) -> tuple:
    return control.stability_margins(loop(m, r_prime, s)[0], returnall=True, method="poly")


def margins_2048(m: dict, r_prime: np.ndarray, s: np.ndarray) -> dict:
    L, num, den, a_s = loop(m, r_prime, s)
    w = np.pi * np.arange(1, GRID + 1) / GRID
    z = np.exp(1j * w)
    lz = L(z)
    p = np.polyval(num, z) + np.polyval(den, z)  # the z^-(n-1) factors cancel in the ratios
    sup = np.abs(np.polyval(a_s, z) / p)
    typ = np.abs(np.polyval(num, z) / p)
    gm, pm, sm, *_ = control.stability_margins(L, returnall=True, method="poly")
    return {
        "modulus_margin": float(np.min(np.abs(1.0 + lz))),
        "sup_peak": float(np.max(sup)),
        "typ_peak": float(np.max(typ)),
        "gm": gm,
        "pm": pm,
    }


def timed(function, repeats: int) -> tuple[float, list[float]]:
    function()  # warm-up
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        function()
        runs.append(time.perf_counter() - t0)
    return statistics.median(runs), runs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="write the medians here")
    parser.add_argument("--repeats", type=int, default=201)
    args = parser.parse_args()
    start_load = load_average()
    results, runs = {}, {}
    for name, m in MODELS.items():
        r_prime, s = sylvester(m)
        jobs = {
            "sylvester": lambda m=m: sylvester(m),
            "margins_poly": lambda m=m, r=r_prime, s=s: margins_poly(m, r, s),
            "margins_2048": lambda m=m, r=r_prime, s=s: margins_2048(m, r, s),
            "design_and_margins_2048": lambda m=m: margins_2048(m, *sylvester(m)),
        }
        for job, function in jobs.items():
            key = f"design/{name}/{job}"
            results[key], runs[key] = timed(function, args.repeats)
            print(f"{key:45s} {results[key] * 1e6:10.1f} us")
    meta = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "control": control.__version__,
        "repeats": args.repeats,
        "grid": GRID,
        **machine(start_load),
    }
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"results": results, "runs": runs, "meta": meta}, f, indent=1)


if __name__ == "__main__":
    main()
