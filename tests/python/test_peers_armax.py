"""ARMAX peer test: ``airmotor identify --model armax:...,method=pem`` against statsmodels.

Data: a seeded ARMAX(2, 2, 1, 1) system (numpy), ``A = 1 - 1.5 q^-1 + 0.7 q^-2``,
``B = 1 + 0.5 q^-1`` (nk = 1: b1 multiplies u(t-1)), ``C = 1 + 0.5 q^-1``, a random binary
input in {-1, 1} and white Gaussian noise (sigma 0.3), N = 2000, from rest; written to CSV and
identified by the runner's command line (the binary in ``$AIRMOTOR_BIN``, else
``target/debug/airmotor``) with ``--split 1.0`` (every sample for estimation).

Peer: statsmodels ``SARIMAX(y, exog=[-y(t-1), -y(t-2), u(t-1), u(t-2)], order=(0, 0, 1),
trend='n')`` on the same samples (the first two dropped, exactly the samples in our cost).
That is the exact ARMAX: the exog coefficients are a1, a2, b1, b2 and ``ma.L1`` is c1 (both
write the MA part as ``1 + c1 q^-1``).

Tolerance, and why: statsmodels maximises the exact Gaussian likelihood (Kalman filter, the
first innovation's initial state integrated out), we minimise the conditional sum of squares
(first prediction error started from e = 0). Both estimators are asymptotically the same; they
differ by O(1/N), here ~1e-4, while the sampling standard deviations are ~5e-3 (a, b) and
~2e-2 (c). ``ATOL = 2e-3`` is ~20 times the expected difference yet below half the smallest
standard deviation, so a real discrepancy (a sign or delay convention, ELS instead of PEM - ELS
misses by ~6e-3 on b2 and ~1e-2 on c1 on these data - or the regression-with-ARMA-errors model)
fails it; the estimates must in addition agree within 0.2 of our standard deviation, and our
standard deviations within 15 % of statsmodels' (both are asymptotic, computed differently).

Then the trap of the rig notes: ``SARIMAX(y, exog=[u(t-1), u(t-2)], order=(2, 0, 1))`` is a
regression with ARMA errors, not ARMAX: the lagged outputs are in the noise model, not in the
regressor, so its deterministic part (its free-run prediction) is a two-tap FIR of the input.
Its one-step-ahead fit looks respectable, its free-run fit and likelihood are far worse.
"""

from __future__ import annotations

import json
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest
from airmotor_bin import runner_binary
from statsmodels.tsa.statespace.sarimax import SARIMAX

ROOT = Path(__file__).resolve().parents[2]
SEED = 20261214
N = 2000
A = (-1.5, 0.7)
B = (1.0, 0.5)
C = (0.5,)
SIGMA = 0.3
NAMES = ("a1", "a2", "b1", "b2", "c1")
# See the module docstring for the reasons.
ATOL = 2e-3
SIGMA_FRACTION = 0.2
STD_RTOL = 0.15


def simulate_armax(u: np.ndarray, e: np.ndarray) -> np.ndarray:
    """A(q) y = B(q) u(t-1) + C(q) e from rest."""
    y = np.zeros(len(u))
    for t in range(len(u)):
        v = e[t]
        for i, a in enumerate(A, start=1):
            if t >= i:
                v -= a * y[t - i]
        for i, b in enumerate(B):
            if t >= 1 + i:
                v += b * u[t - 1 - i]
        for k, c in enumerate(C, start=1):
            if t >= k:
                v += c * e[t - k]
        y[t] = v
    return y


def free_run(a: list[float], b: list[float], u: np.ndarray) -> np.ndarray:
    """Simulation of B/A u(t-1) from rest (model predicted output)."""
    y = np.zeros(len(u))
    for t in range(len(u)):
        v = 0.0
        for i, ai in enumerate(a, start=1):
            if t >= i:
                v -= ai * y[t - i]
        for i, bi in enumerate(b):
            if t >= 1 + i:
                v += bi * u[t - 1 - i]
        y[t] = v
    return y


def fit_percent(y: np.ndarray, yhat: np.ndarray) -> float:
    """100 (1 - |y - yhat| / |y - mean(y)|)."""
    return float(100.0 * (1.0 - np.linalg.norm(y - yhat) / np.linalg.norm(y - y.mean())))


def sarimax(endog: np.ndarray, exog: np.ndarray, order: tuple[int, int, int]):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # convergence chatter of the optimiser
        result = SARIMAX(endog, exog=exog, order=order, trend="n").fit(disp=False, maxiter=200)
    return result


@pytest.fixture(scope="module")
def experiment(tmp_path_factory):
    rng = np.random.default_rng(SEED)
    u = rng.choice([-1.0, 1.0], size=N)
    e = SIGMA * rng.standard_normal(N)
    y = simulate_armax(u, e)
    folder = tmp_path_factory.mktemp("armax_peer")
    data = folder / "data.csv"
    table = np.column_stack([0.01 * np.arange(N), u, y])
    np.savetxt(data, table, delimiter=",", header="time,u,y", comments="", fmt="%.17g")
    out = folder / "out.json"
    cmd = [
        str(runner_binary()),
        "identify",
        str(data),
        "--input",
        "u",
        "--output",
        "y",
        "--model",
        "armax:na=2,nb=2,nc=1,nk=1,method=pem",
        "--split",
        "1.0",
        "--json",
        str(out),
    ]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, f"{' '.join(cmd)} failed ({run.returncode}):\n{run.stdout}\n{run.stderr}"
    report = json.loads(out.read_text())
    models = report.get("models")
    assert models, f"no models in {out}: {sorted(report)}"
    model = models[0]
    kind = model.get("kind", model.get("model", {}).get("kind"))
    assert kind == "armax", f"first model is {kind}: {sorted(model)}"
    assert "parameters" in model, f"no parameters in the model's JSON: {sorted(model)}"
    ours = {p["name"]: (float(p["value"]), float(p["std"])) for p in model["parameters"]}
    assert sorted(ours) == sorted(NAMES), ours

    t = np.arange(2, N)
    armax_exog = np.column_stack([-y[t - 1], -y[t - 2], u[t - 1], u[t - 2]])
    exact = sarimax(y[t], armax_exog, (0, 0, 1))
    arma_errors = sarimax(y[t], np.column_stack([u[t - 1], u[t - 2]]), (2, 0, 1))
    return {"u": u, "y": y, "t": t, "ours": ours, "exact": exact, "arma_errors": arma_errors}


def test_cli_armax_pem_matches_statsmodels_exact_armax(experiment):
    ours, exact = experiment["ours"], experiment["exact"]
    theirs = dict(zip(NAMES, exact.params[:5]))
    their_std = dict(zip(NAMES, exact.bse[:5]))
    lines = [
        f"{n}: ours {ours[n][0]:+.6f} +- {ours[n][1]:.6f}   statsmodels {theirs[n]:+.6f} +- {their_std[n]:.6f}"
        f"   diff {ours[n][0] - theirs[n]:+.2e}"
        for n in NAMES
    ]
    print("\n".join(lines))
    for n in NAMES:
        value, std = ours[n]
        diff = abs(value - theirs[n])
        assert diff <= ATOL, f"{n}: |{value} - {theirs[n]}| = {diff:.2e} > {ATOL}\n" + "\n".join(lines)
        assert diff <= SIGMA_FRACTION * std, f"{n}: {diff:.2e} > {SIGMA_FRACTION} sigma ({std})\n" + "\n".join(lines)
        assert abs(std - their_std[n]) <= STD_RTOL * their_std[n], f"{n}: std {std} vs {their_std[n]}"
    # Both near the truth too (within 4 sigma), so neither converged somewhere odd.
    for n, true in zip(NAMES, A + B + C):
        assert abs(ours[n][0] - true) <= 4 * ours[n][1], f"{n}: {ours[n]} vs truth {true}"


def test_regression_with_arma_errors_is_a_different_worse_model(experiment):
    u, y, t, ours = experiment["u"], experiment["y"], experiment["t"], experiment["ours"]
    exact, arma_errors = experiment["exact"], experiment["arma_errors"]
    ours_free = fit_percent(y[t], free_run([ours["a1"][0], ours["a2"][0]], [ours["b1"][0], ours["b2"][0]], u)[t])
    beta = arma_errors.params[:2]
    theirs_free = fit_percent(y[t], np.column_stack([u[t - 1], u[t - 2]]) @ beta)
    ours_osa = fit_percent(y[t], exact.fittedvalues)
    theirs_osa = fit_percent(y[t], arma_errors.fittedvalues)
    print(
        f"free-run fit: ARMAX {ours_free:.1f} %, regression with ARMA errors {theirs_free:.1f} %\n"
        f"one-step fit: ARMAX {ours_osa:.1f} %, regression with ARMA errors {theirs_osa:.1f} %\n"
        f"log-likelihood: ARMAX {exact.llf:.1f}, regression with ARMA errors {arma_errors.llf:.1f}\n"
        f"regression with ARMA errors: beta {beta}, AR {arma_errors.arparams}, MA {arma_errors.maparams}"
    )
    # A different model: its input coefficients are not b1, b2 and its AR part is not -a.
    assert abs(beta[0] - ours["b1"][0]) > 0.2 and abs(beta[1] - ours["b2"][0]) > 0.1
    # Worse where it matters: free run, and the likelihood.
    assert ours_free > 60.0, ours_free
    assert theirs_free < ours_free - 40.0, (ours_free, theirs_free)
    assert arma_errors.llf < exact.llf - 500.0, (exact.llf, arma_errors.llf)
    # One step ahead flatters it (the trap): it still looks respectable there.
    assert theirs_osa > 60.0 and ours_osa > theirs_osa, (ours_osa, theirs_osa)
