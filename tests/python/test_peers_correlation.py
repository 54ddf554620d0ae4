"""Peer test of the correlation tests: the five Billings-Voon functions that ``airmotor identify``
reports for a model (``sysid/src/validate/correlation.rs``) equal a small numpy implementation
of the same estimator, written here from its definition, to 1e-12.

The runner (``$AIRMOTOR_BIN`` or the newest of ``target/{debug,release}/airmotor``) identifies an
ARX(2, 2, 1) model on a CSV written here, estimation set = the whole record::

    airmotor identify DATA.csv --input u --output y --model arx:na=2,nb=2,nk=1 --split 1.0 \\
        --json OUT.json --lags 20 [--normalize]

Its JSON lists, per model, the model (``a``, ``b``, ``orders.nk``, ``input_scaling``,
``output_scaling``; parameters printed to full precision) and ``correlation``: per test ``lags``,
``values``, ``band``, ``outside``, ``pass``, computed from the one-step-ahead residuals on the
estimation set. To stay independent of the ARX fit, the test recomputes those residuals in
numpy from the printed parameters and the data (they agree with the runner's to ~1e-15), then
the five functions, and compares every lag. The residuals and the input are raw (unscaled):
the estimator makes the tests invariant to an offset and a scale of either signal, so the
same values must come out with ``--normalize``.

The estimator (the air-motor reference, sections 3 and 8): over the N used samples (the first
max_lag = max(na, nk + nb - 1) samples are not predicted), e' = e - mean(e), u' = u - mean(u);
u2' = u'^2 - mean(u'^2), e2' = e'^2 - mean(e'^2), (e'u')' = e'u' - mean(e'u');
r_ab(tau) = sum_t a(t - tau) b(t) / sqrt(sum a^2 sum b^2) over the overlapping range, one global
normalisation per test; band 1.96 / sqrt(N); phi_eeu(tau) pairs e'(t) with (e'u')'(t - 1 - tau),
tau = 0..L. A test passes when at most 5% of its m judged lags (phi_ee: tau != 0) are outside
the band and none is outside the simultaneous band z_m / sqrt(N), z_m = Phi^-1(1 - 0.025 / m).

Until the runner has the ``identify`` command the test is skipped (not failed), saying so.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from statistics import NormalDist

import numpy as np
import pytest
from airmotor_bin import runner_binary, target_dir

ROOT = Path(__file__).resolve().parents[2]
NAMES = ("phi_ee", "phi_ue", "phi_u2e", "phi_u2e2", "phi_eeu")
LAGS = 20
N = 4000
SEED = 20240611
# |rust - numpy| <= TOL for every correlation value.
TOL = 1e-12


# --- the estimator, in numpy ------------------------------------------------------------------


def lagged(a: np.ndarray, b: np.ndarray, shift: int) -> float:
    """sum_t a(t - shift) b(t) over the t where both samples exist."""
    n = len(a)
    if shift >= 0:
        return float(np.dot(a[: n - shift], b[shift:]))
    return float(np.dot(a[-shift:], b[: n + shift]))


def five_tests(u: np.ndarray, e: np.ndarray, lags: int = LAGS) -> dict[str, tuple[list[int], np.ndarray]]:
    """The five normalised correlation functions of the used samples u, e (one run)."""
    u = np.asarray(u, dtype=np.float64)
    e = np.asarray(e, dtype=np.float64)
    up = u - u.mean()
    ep = e - e.mean()
    u2 = up * up - np.mean(up * up)
    e2 = ep * ep - np.mean(ep * ep)
    eu = ep * up - np.mean(ep * up)

    def r(a: np.ndarray, b: np.ndarray, shifts: range) -> np.ndarray:
        norm = np.sqrt(np.dot(a, a) * np.dot(b, b))
        return np.array([lagged(a, b, s) for s in shifts]) / norm

    sym = range(-lags, lags + 1)
    return {
        "phi_ee": (list(sym), r(ep, ep, sym)),
        "phi_ue": (list(sym), r(up, ep, sym)),
        "phi_u2e": (list(sym), r(u2, ep, sym)),
        "phi_u2e2": (list(sym), r(u2, e2, sym)),
        "phi_eeu": (list(range(lags + 1)), r(eu, ep, range(1, lags + 2))),
    }


def verdict(name: str, lags: list[int], values: np.ndarray, n: int) -> tuple[list[int], bool, float, float]:
    """(outside, pass, band, simultaneous band) of one test."""
    judged = [(t, v) for t, v in zip(lags, values) if name != "phi_ee" or t != 0]
    band = 1.96 / np.sqrt(n)
    simultaneous = NormalDist().inv_cdf(1.0 - 0.025 / len(judged)) / np.sqrt(n)
    outside = [t for t, v in judged if not abs(v) <= band]
    spike = any(not abs(v) <= simultaneous for _, v in judged)
    return outside, len(outside) <= 0.05 * len(judged) and not spike, band, simultaneous


def arx_residuals(model: dict, u: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, int]:
    """One-step-ahead residuals (raw units) of an ARX model from the report, and max_lag."""
    a = np.asarray(model["a"], dtype=np.float64)
    b = np.asarray(model["b"], dtype=np.float64)
    nk = int(model["orders"]["nk"])
    si, so = model["input_scaling"], model["output_scaling"]
    us = (u - si["offset"]) / si["scale"]
    ys = (y - so["offset"]) / so["scale"]
    n0 = max(len(a), nk + len(b) - 1 if len(b) else 0)
    t = np.arange(n0, len(y))
    pred = np.zeros(len(t))
    for j, bj in enumerate(b):
        pred += bj * us[t - nk - j]
    for i, ai in enumerate(a):
        pred -= ai * ys[t - 1 - i]
    yhat = pred * so["scale"] + so["offset"]
    return y[n0:] - yhat, n0


# --- the data -----------------------------------------------------------------------------------


def make_data(kind: str) -> tuple[np.ndarray, np.ndarray]:
    """An ARX(2, 2, 1) plant with coloured noise (so the tests have something to find), driven
    by a 900 / 1050 count PRBS or by a multi-level random input around 975 counts."""
    rng = np.random.default_rng(SEED)
    if kind == "prbs":
        u = np.where(rng.random(N) < 0.5, 900.0, 1050.0)
        u = np.repeat(u[: N // 3 + 1], 3)[:N]
    else:
        u = 975.0 + 75.0 * rng.uniform(-1.0, 1.0, N)
    w = rng.standard_normal(N)
    us = (u - 975.0) / 75.0
    y = np.zeros(N)
    for t in range(2, N):
        y[t] = (
            1.5 * y[t - 1] - 0.7 * y[t - 2] + us[t - 1] + 0.5 * us[t - 2]
            + 0.2 * (w[t] + 0.5 * w[t - 1]) + 0.05 * us[t - 1] ** 2
        )
    return u, 300.0 + 50.0 * y


def identify(tmp_path: Path, u: np.ndarray, y: np.ndarray, normalize: bool) -> dict:
    binary = runner_binary()
    help_run = subprocess.run([str(binary), "identify", "--help"], capture_output=True, text=True)
    if help_run.returncode != 0:
        pytest.skip(f"{binary} has no `identify` command yet: {help_run.stderr.strip()[:200]}")
    data = tmp_path / "data.csv"
    table = np.column_stack([0.01 * np.arange(N), u, y])
    np.savetxt(data, table, delimiter=",", header="time,u,y", comments="", fmt="%.17g")
    out = tmp_path / "report.json"
    cmd = [
        str(binary), "identify", str(data), "--input", "u", "--output", "y",
        "--model", "arx:na=2,nb=2,nk=1", "--split", "1.0", "--json", str(out),
        "--lags", str(LAGS),
    ]
    if normalize:
        cmd.append("--normalize")
    run = subprocess.run(cmd, capture_output=True, text=True)
    assert run.returncode == 0, f"{' '.join(cmd)}\n{run.stdout}\n{run.stderr}"
    return json.loads(out.read_text())


@pytest.mark.parametrize("normalize", [False, True], ids=["raw", "normalized"])
@pytest.mark.parametrize("kind", ["prbs", "multilevel"])
def test_correlation_functions_equal_numpy(tmp_path: Path, kind: str, normalize: bool) -> None:
    u, y = make_data(kind)
    report = identify(tmp_path, u, y, normalize)
    (entry,) = report["models"]
    model = entry["model"]
    assert len(model["a"]) == 2 and len(model["b"]) == 2 and model["orders"]["nk"] == 1
    e, n0 = arx_residuals(model, u, y)
    n = N - n0
    want = five_tests(u[n0:], e)
    corr = entry["correlation"]
    assert sorted(corr) == sorted(NAMES)
    for name in NAMES:
        got = corr[name]
        lags, values = want[name]
        assert got["lags"] == lags, name
        assert len(got["values"]) == len(values), name
        diff = np.max(np.abs(np.asarray(got["values"], dtype=np.float64) - values))
        assert diff <= TOL, f"{name}: max |rust - numpy| = {diff:.3e}"
        outside, passed, band, simultaneous = verdict(name, lags, values, n)
        assert abs(got["band"] - band) <= 1e-15, name
        if "simultaneous_band" in got:
            assert abs(got["simultaneous_band"] - simultaneous) <= 1e-14, name
        # The verdicts are compared unless a value sits on a band edge (within the tolerance).
        edges = [band, simultaneous]
        if all(abs(abs(v) - b) > 1e-9 for v in values for b in edges):
            assert got["outside"] == outside, name
            assert got["pass"] == passed, name
    # The data was made to fail: coloured noise and a quadratic term the ARX model lacks.
    assert not corr["phi_ee"]["pass"]
    # The report says how the values were computed.
    assert "1.96/sqrt(N)" in json.dumps(entry)


def test_numpy_estimator_on_white_noise() -> None:
    """The numpy reference itself: r_ee(0) = 1, symmetric, inside the band for white noise."""
    rng = np.random.default_rng(1)
    e = rng.standard_normal(20_000)
    u = rng.standard_normal(20_000)
    tests = five_tests(u, e)
    lags, ee = tests["phi_ee"]
    assert ee[LAGS] == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(ee, ee[::-1], atol=1e-15)
    assert np.max(np.abs(np.delete(ee, LAGS))) < 4.0 / np.sqrt(len(e))
