"""ARX and RLS peer tests: ``airmotor identify --model arx:... --model rls:...`` against numpy.

Data: a seeded ARX(2, 2, 1) system (numpy), ``A = 1 - 1.5 q^-1 + 0.7 q^-2``, ``B = 1 + 0.5
q^-1`` (nk = 1: b1 multiplies u(t-1)), driven by a binary PRBS in {0, 1} that holds each level
for 1..5 samples, white Gaussian noise (sigma 0.1), N = 2000 from rest. The CSV holds ``time``,
the PRBS as the integers ``0`` / ``1`` (an integer-typed column: nothing may truncate) and the
output written with 17 significant digits (exact round trip). The runner's command line (the
binary in ``$AIRMOTOR_BIN``, else ``target/debug/airmotor``) identifies

    airmotor identify DATA.csv --input prbs --output speed --model arx:na=2,nb=2,nk=1
        --model rls:na=3,nb=3,nk=1,lambda=0.95 --split 0.5 --json OUT.json

and the peers recompute on the estimation half (the first 1000 samples), with the scaling the
report says was applied (identity here):

- ARX: ``numpy.linalg.lstsq`` on the regressors ``[-y(t-1), -y(t-2), u(t-1), u(t-2)]`` for
  t = 2 .. 999 (every lag inside the half). The estimates must agree to 1e-9 relative (both
  are backward-stable least-squares solvers on a well-conditioned problem, cond ~ 30: they
  agree to ~1e-14); the noise variance SSE / (N - p) and the standard deviations
  ``sqrt(diag(sigma^2 (R' R)^-1))`` (numpy's QR) to 1e-9 relative as well, and ``significant``
  must be ``|value| > std``.
- RLS: a plain-Python loop implementing exactly the runner's update (Bierman's UD
  factorisation with forgetting, ``P0 = 1000 I``, ``theta0 = 0``, the same operations in the
  same order) on the regressors ``[-y(t-1..t-3), u(t-1..t-3)]``, t = 3 .. 999. The trajectory
  (theta after every update) must agree to 1e-9 (relative + absolute); the IAE
  (sum of |a-priori error|) to 1e-9 relative. The loop itself is checked against the
  covariance recursion ``P = (P - K x' P) / lambda`` on a short, well-conditioned run.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from airmotor_bin import runner_binary

ROOT = Path(__file__).resolve().parents[2]
SEED = 20261215
N = 2000
SPLIT = 0.5
A = (-1.5, 0.7)
B = (1.0, 0.5)
SIGMA = 0.1
LAMBDA = 0.95
DELTA = 1000.0
ARX_SPEC = "arx:na=2,nb=2,nk=1"
RLS_SPEC = "rls:na=3,nb=3,nk=1,lambda=0.95"
# See the module docstring for the reasons.
RTOL = 1e-9
ATOL = 1e-9


def prbs(rng: np.random.Generator, n: int) -> np.ndarray:
    """A binary sequence in {0, 1} (integers) holding each level for 1..5 samples."""
    out: list[int] = []
    level = 1
    while len(out) < n:
        level = 1 - level if rng.random() < 0.5 else level
        out.extend([level] * int(rng.integers(1, 6)))
    return np.array(out[:n], dtype=np.int64)


def simulate(u: np.ndarray, e: np.ndarray) -> np.ndarray:
    """A(q) y = B(q) u(t-1) + e from rest."""
    y = np.zeros(len(u))
    for t in range(len(u)):
        v = e[t]
        for i, a in enumerate(A, start=1):
            if t >= i:
                v -= a * y[t - i]
        for i, b in enumerate(B):
            if t >= 1 + i:
                v += b * u[t - 1 - i]
        y[t] = v
    return y


def regressors(u: np.ndarray, y: np.ndarray, na: int, nb: int, nk: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows [-y(t-1) .. -y(t-na), u(t-nk) .. u(t-nk-nb+1)] for every t with all lags inside."""
    lag = max(na, nk + nb - 1 if nb else 0)
    rows = []
    for t in range(lag, len(y)):
        rows.append([-y[t - i] for i in range(1, na + 1)] + [u[t - nk - j] for j in range(nb)])
    return np.array(rows, dtype=float), y[lag:].astype(float)


def ud_rls(x: np.ndarray, y: np.ndarray, lam: float, delta: float) -> tuple[np.ndarray, np.ndarray]:
    """Bierman's UD RLS with forgetting, the runner's operations in the runner's order.

    P = U D U' (U unit upper triangular), P0 = delta I, theta0 = 0. Returns the trajectory
    (theta after every update) and the a-priori errors.
    """
    n = x.shape[1]
    theta = [0.0] * n
    u = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    d = [float(delta)] * n
    inv_lam = 1.0 / lam
    trajectory, errors = [], []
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
        alphas = [lam]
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
        trajectory.append(list(theta))
        errors.append(e)
    return np.array(trajectory), np.array(errors)


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """The data (numpy), the CSV and the runner's JSON report."""
    rng = np.random.default_rng(SEED)
    u = prbs(rng, N)
    y = simulate(u.astype(float), SIGMA * rng.standard_normal(N))
    folder = tmp_path_factory.mktemp("arx_rls")
    csv = folder / "data.csv"
    lines = ["time,prbs,speed"]
    lines += [f"{0.01 * t:.2f},{int(u[t])},{float(y[t])!r}" for t in range(N)]
    csv.write_text("\n".join(lines) + "\n")
    assert ",0," in csv.read_text() and ",1," in csv.read_text(), "the input column must hold integers"
    out = folder / "report.json"
    cmd = [
        str(runner_binary()), "identify", str(csv), "--input", "prbs", "--output", "speed",
        "--model", ARX_SPEC, "--model", RLS_SPEC, "--split", str(SPLIT), "--json", str(out),
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, f"{' '.join(cmd)}\nstdout: {done.stdout}\nstderr: {done.stderr}"
    report = json.loads(out.read_text())
    cut = int(round(N * SPLIT))
    return {"u": u[:cut], "y": y[:cut], "report": report}


def model_of(report: dict, kind: str) -> dict:
    found = [m for m in report["models"] if m["kind"] == kind]
    assert len(found) == 1, f"one {kind} model expected in {[m['kind'] for m in report['models']]}"
    return found[0]


def scaled(study: dict, model: dict) -> tuple[np.ndarray, np.ndarray]:
    """The estimation half as the model saw it (the report's scaling; identity by default)."""
    inner = model.get("model", {})
    si = inner.get("input_scaling", {"offset": 0.0, "scale": 1.0})
    so = inner.get("output_scaling", {"offset": 0.0, "scale": 1.0})
    u = (study["u"].astype(float) - si["offset"]) / si["scale"]
    y = (study["y"] - so["offset"]) / so["scale"]
    return u, y


def test_convention_is_stated(study: dict) -> None:
    assert "nk = 1: b1 multiplies u(t-1)" in study["report"]["convention"]


def test_arx_equals_numpy_lstsq(study: dict) -> None:
    model = model_of(study["report"], "arx")
    u, y = scaled(study, model)
    x, target = regressors(u, y, 2, 2, 1)
    theta, *_ = np.linalg.lstsq(x, target, rcond=None)
    params = {p["name"]: p for p in model["parameters"]}
    assert list(params) == ["a1", "a2", "b1", "b2"]
    ours = np.array([params[n]["value"] for n in ("a1", "a2", "b1", "b2")])
    np.testing.assert_allclose(ours, theta, rtol=RTOL, atol=0)
    # Not the truth exactly (noise), but close: the data are what we think they are.
    np.testing.assert_allclose(theta, A + B, atol=0.05)
    # Noise variance SSE / (N - p) and standard deviations sqrt(diag(sigma^2 (R'R)^-1)).
    resid = target - x @ theta
    sigma2 = resid @ resid / (len(target) - 4)
    np.testing.assert_allclose(model["noise_variance"], sigma2, rtol=RTOL)
    r = np.linalg.qr(x, mode="r")
    rinv = np.linalg.inv(r)
    std = np.sqrt(np.diag(sigma2 * rinv @ rinv.T))
    ours_std = np.array([params[n]["std"] for n in ("a1", "a2", "b1", "b2")])
    np.testing.assert_allclose(ours_std, std, rtol=RTOL)
    for n in ("a1", "a2", "b1", "b2"):
        assert params[n]["significant"] == (abs(params[n]["value"]) > params[n]["std"])


def test_rls_trajectory_equals_the_numpy_ud_loop(study: dict) -> None:
    model = model_of(study["report"], "rls")
    u, y = scaled(study, model)
    x, target = regressors(u, y, 3, 3, 1)
    reference, errors = ud_rls(x, target, LAMBDA, DELTA)
    rls = model["rls"]
    trajectory = np.array(rls["trajectory"], dtype=float)
    assert trajectory.shape == reference.shape, "one theta per regression row of the estimation half"
    np.testing.assert_allclose(trajectory, reference, rtol=RTOL, atol=ATOL)
    np.testing.assert_allclose(rls["iae"], np.abs(errors).sum(), rtol=RTOL)
    final = [p["value"] for p in model["parameters"]]
    np.testing.assert_allclose(final, reference[-1], rtol=RTOL, atol=ATOL)
    assert rls["lost_definiteness"] is False


def test_numpy_ud_loop_is_the_rls_recursion() -> None:
    """The peer itself: on a short well-conditioned run, UD = the covariance recursion."""
    rng = np.random.default_rng(7)
    n, lam, delta = 4, 0.9, 10.0
    x = rng.standard_normal((40, n))
    y = x @ np.array([0.5, -1.0, 2.0, 0.25]) + 0.01 * rng.standard_normal(40)
    trajectory, _ = ud_rls(x, y, lam, delta)
    theta, p = np.zeros(n), delta * np.eye(n)
    for t in range(len(y)):
        px = p @ x[t]
        k = px / (lam + x[t] @ px)
        theta = theta + k * (y[t] - x[t] @ theta)
        p = (p - np.outer(k, px)) / lam
        np.testing.assert_allclose(trajectory[t], theta, rtol=1e-10, atol=1e-10)
