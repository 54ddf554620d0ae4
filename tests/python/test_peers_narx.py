"""NARX peer tests: ``airmotor identify --model grnn:/rbf:/poly:/anfis:`` and ``airmotor
predict`` against numpy written here and against SysIdentPy 0.9.0 (FROLS polynomial NARX).

Data: a seeded nonlinear NARX system resembling the air motor at low speed: the valve command
``u`` is an amplitude-modulated PRBS (APRBS) of the integers 0 .. 10 (each level held 2 .. 12
samples), seen through a dead band and a saturation,

    w(t) = min(max(u(t-1) / 10 - 0.3, 0), 0.5)
    y(t) = 0.75 y(t-1) + 0.1 y(t-2) + 0.8 w(t) - 0.15 y(t-1)^2 + e(t),   e ~ N(0, 0.01^2)

from rest, N = 1000 (y stays in about [0, 1.25]; stable: the linearisation's poles stay inside
the unit circle over that range). The CSV holds ``time``, ``u`` as integers (an integer-typed
column: nothing may truncate) and ``y`` written with 17 significant digits (exact round trip);
a second CSV holds the test half alone (samples 500 .. 999, the same text). The runner (the
binary in ``$AIRMOTOR_BIN``, else ``target/debug/airmotor``) identifies, one model per call,

    airmotor identify DATA.csv --input u --output y --model SPEC --split 0.5 --normalize
        --json OUT.json --save-models DIR

and predicts the test half with the saved model,

    airmotor predict DIR/NAME.json TEST.csv --input u --output y --mode osa|free-run
        --output-file PRED.csv

The peers work from the saved model only (``{"kind", "lags", "network", "input_scaling",
"output_scaling", ...}``): regressors ``x(t) = [y(t-1..t-ny), u(t-nk..t-nk-nu+1)]`` in scaled
units ``(raw - offset) / scale``, predictions back in raw units; the first ``max_lag`` samples
of a set use the measured output and are not scored; in free run only model outputs are fed
back from then on.

- GRNN ``grnn:ny=1,nu=2,nk=1,spread=0.7``: the stored samples and targets are the scaled
  estimation-half regressors and outputs (1e-12); a numpy GRNN
  ``w_i = exp(-((0.8326 / spread) ||x - s_i||)^2)``, ``yhat = sum w_i t_i / sum w_i`` gives the
  OSA and free-run predictions of the test half, which must equal ``airmotor predict``'s to
  1e-9 (absolute + relative: the same sums in a different order and with a shifted exponent
  in Rust, ~1e-15 apart, and free run on a stable system does not amplify that); the report's
  test MSEs equal the MSEs of those predictions (1e-9 relative).
- RBF ``rbf:ny=2,nu=2,nk=1,centres=kmeans|ols,units=8,spread=0.8,seed=3``: from the saved
  centres and spreads, the Gaussian design ``phi_i = exp(-((0.8326 / spread_i) ||x - c_i||)^2)``
  plus a column of ones on the estimation half; ``numpy.linalg.lstsq`` for ``[weights, bias]``
  must agree with the saved ones to 1e-9 relative to the largest weight (scaled by the
  design's condition number over 1e4 were it worse than that: a least-squares solution is
  only that well determined; here cond ~ 25 and ~ 180, and they agree to ~1e-14); the numpy
  OSA and free-run predictions of the test half equal ``airmotor predict``'s to 1e-9 (the
  GRNN's reasons; ~1e-15 apart here).
- SysIdentPy FROLS (``order_selection=False``, ``n_terms=10``, batch ``LeastSquares`` passed
  explicitly: its default is recursive least squares; degree 2, ``ylag=2``, ``xlag=2``: the
  same regressors as ny=2, nu=2, nk=1) on the raw estimation half (input cast to float: it
  truncates free-run predictions of integer inputs), free run on the test half from its
  first two measured samples, MSE over the rest. The best of our
  ``poly:ny=2,nu=2,nk=1,degree=2,terms=10``, the two RBFs and
  ``anfis:ny=1,nu=1,nk=1,mfs=3,partition=grid`` (2 inputs x 3 Gaussian MFs = 9 rules; the
  report's ``models[i].test.mpo.mse``) must be at least as accurate in free run, and our
  polynomial alone within 25 % of SysIdentPy's (the same model class and selection method);
  all are printed (``pytest -s``).
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from airmotor_bin import runner_binary

ROOT = Path(__file__).resolve().parents[2]
SEED = 20261214
N = 1000
SPLIT = 0.5
CUT = int(round(N * SPLIT))
SIGMA = 0.01
LEVELS = 11  # u in 0 .. 10
HOLD = (2, 12)
HALF_WIDTH = 0.8326  # radbas(0.8326) = 0.5

GRNN_SPEC = "grnn:ny=1,nu=2,nk=1,spread=0.7,name=grnn"
RBF_SPECS = {
    "rbf_kmeans": "rbf:ny=2,nu=2,nk=1,centres=kmeans,units=8,spread=0.8,seed=3,name=rbf_kmeans",
    "rbf_ols": "rbf:ny=2,nu=2,nk=1,centres=ols,units=8,spread=0.8,seed=3,name=rbf_ols",
}
POLY_SPEC = "poly:ny=2,nu=2,nk=1,degree=2,terms=10,name=poly"
ANFIS_SPEC = "anfis:ny=1,nu=1,nk=1,mfs=3,partition=grid,name=anfis"
# See the module docstring for the reasons.
RTOL = 1e-9
ATOL = 1e-9
EXACT = 1e-12


def run(cmd: list[str]) -> subprocess.CompletedProcess:
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, f"{' '.join(cmd)}\nstdout: {done.stdout}\nstderr: {done.stderr}"
    return done


def aprbs(rng: np.random.Generator, n: int) -> np.ndarray:
    """Integer levels 0 .. LEVELS-1, each held HOLD[0] .. HOLD[1] samples."""
    out: list[int] = []
    while len(out) < n:
        out.extend([int(rng.integers(0, LEVELS))] * int(rng.integers(HOLD[0], HOLD[1] + 1)))
    return np.array(out[:n], dtype=np.int64)


def plant(u: np.ndarray, e: np.ndarray) -> np.ndarray:
    """The low-speed-like NARX system of the module docstring, from rest."""
    y = np.zeros(len(u))
    for t in range(len(u)):
        w = min(max(u[t - 1] / 10.0 - 0.3, 0.0), 0.5) if t >= 1 else 0.0
        y1 = y[t - 1] if t >= 1 else 0.0
        y2 = y[t - 2] if t >= 2 else 0.0
        y[t] = 0.75 * y1 + 0.1 * y2 + 0.8 * w - 0.15 * y1 * y1 + e[t]
    return y


def write_csv(path: Path, u: np.ndarray, y: np.ndarray, t0: int = 0) -> None:
    lines = ["time,u,y"]
    lines += [f"{0.01 * (t0 + k):.2f},{int(u[k])},{float(y[k]):.17g}" for k in range(len(u))]
    path.write_text("\n".join(lines) + "\n")


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """The data (numpy), the two CSVs, and a cache of identified models."""
    rng = np.random.default_rng(SEED)
    u = aprbs(rng, N)
    y = plant(u.astype(float), SIGMA * rng.standard_normal(N))
    folder = tmp_path_factory.mktemp("narx")
    csv, test_csv = folder / "data.csv", folder / "test.csv"
    write_csv(csv, u, y)
    write_csv(test_csv, u[CUT:], y[CUT:], CUT)
    text = csv.read_text()
    assert ",0," in text and ",10," in text, "the input column must hold integers"
    return {"u": u, "y": y, "csv": csv, "test_csv": test_csv, "folder": folder, "models": {}}


def identified(study: dict, name: str, spec: str) -> dict:
    """`airmotor identify` with one model (cached): its report entry and its saved model."""
    if name not in study["models"]:
        folder = study["folder"] / name
        folder.mkdir()
        out, saved = folder / "report.json", folder / "models"
        run([
            str(runner_binary()), "identify", str(study["csv"]), "--input", "u", "--output", "y",
            "--model", spec, "--split", str(SPLIT), "--normalize", "--json", str(out),
            "--save-models", str(saved),
        ])  # fmt: skip
        report = json.loads(out.read_text())
        assert report["estimation_samples"] == CUT and report["test_samples"] == N - CUT
        entries = [m for m in report["models"] if m["name"] == name]
        assert len(entries) == 1, f"one model named {name} expected in {[m['name'] for m in report['models']]}"
        path = saved / f"{name}.json"
        assert path.is_file(), f"--save-models wrote {sorted(p.name for p in saved.iterdir())}"
        study["models"][name] = {"report": entries[0], "model": json.loads(path.read_text()), "path": path}
    return study["models"][name]


def predicted(study: dict, name: str, mode: str) -> tuple[np.ndarray, np.ndarray]:
    """`airmotor predict` on the test half: (measured, predicted), one row per sample."""
    entry = study["models"][name]
    out = entry["path"].with_name(f"{name}_{mode}.csv")
    run([
        str(runner_binary()), "predict", str(entry["path"]), str(study["test_csv"]), "--input", "u",
        "--output", "y", "--mode", mode, "--output-file", str(out),
    ])  # fmt: skip
    lines = out.read_text().splitlines()
    header = [h.strip().strip('"') for h in lines[0].split(",")]
    assert "measured" in header and "predicted" in header, f"columns {header}"
    rows = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    assert rows.shape[0] == N - CUT, "one prediction per sample of the file"
    return rows[:, header.index("measured")], rows[:, header.index("predicted")]


# --- the model contract, read the same way for every network ---------------------------------


def lags_of(model: dict) -> tuple[int, int, int, int]:
    lags = model["lags"]
    assert lags.get("ne", 0) == 0, "NARX models only here"
    return lags["ny"], lags["nu"], lags["nk"], lags.get("ne", 0)


def max_lag(model: dict) -> int:
    ny, nu, nk, _ = lags_of(model)
    return max(ny, nk + nu - 1 if nu else 0)


def scale(model: dict, u: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    si, so = model["input_scaling"], model["output_scaling"]
    return (u.astype(float) - si["offset"]) / si["scale"], (y.astype(float) - so["offset"]) / so["scale"]


def unscale(model: dict, y: np.ndarray | float) -> np.ndarray | float:
    so = model["output_scaling"]
    return y * so["scale"] + so["offset"]


def regressor(model: dict, ys: np.ndarray, us: np.ndarray, t: int) -> np.ndarray:
    """[y(t-1) .. y(t-ny), u(t-nk) .. u(t-nk-nu+1)]."""
    ny, nu, nk, _ = lags_of(model)
    return np.array([ys[t - i] for i in range(1, ny + 1)] + [us[t - nk - j] for j in range(nu)])


def design(model: dict, u: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Scaled regressors and targets of a set, t = max_lag .. n-1."""
    us, ys = scale(model, u, y)
    rows = range(max_lag(model), len(y))
    return np.array([regressor(model, ys, us, t) for t in rows]), ys[max_lag(model) :]


def simulate(model: dict, f, u: np.ndarray, y: np.ndarray, mode: str) -> np.ndarray:
    """Raw predictions of a set by the static map `f` (scaled regressor -> scaled output)."""
    us, ys = scale(model, u, y)
    n0 = max_lag(model)
    state = ys.copy()
    yhat = y.astype(float).copy()
    for t in range(n0, len(y)):
        p = f(regressor(model, ys if mode == "osa" else state, us, t))
        if mode == "free-run":
            state[t] = p
        yhat[t] = unscale(model, p)
    return yhat


def mse(y: np.ndarray, yhat: np.ndarray, n0: int) -> float:
    return float(np.mean((y[n0:] - yhat[n0:]) ** 2))


# --- numpy networks ----------------------------------------------------------------------------


def gaussian(x: np.ndarray, centres: np.ndarray, spreads: np.ndarray | float) -> np.ndarray:
    """exp(-((0.8326 / spread) ||x - c||)^2), rows of x against rows of centres."""
    x = np.atleast_2d(x)
    d = np.sqrt(((x[:, None, :] - centres[None, :, :]) ** 2).sum(axis=2))
    return np.exp(-(((HALF_WIDTH / np.asarray(spreads)) * d) ** 2))


def grnn_map(net: dict):
    samples, targets = np.array(net["samples"], dtype=float), np.array(net["targets"], dtype=float)

    def f(x: np.ndarray) -> float:
        w = gaussian(x, samples, net["spread"])[0]
        return float(w @ targets / w.sum())

    return f


def rbf_map(net: dict):
    centres, spreads = np.array(net["centres"], dtype=float), np.array(net["spreads"], dtype=float)
    weights = np.array(net["weights"], dtype=float)

    def f(x: np.ndarray) -> float:
        return float(net["bias"] + gaussian(x, centres, spreads)[0] @ weights)

    return f


def check_predictions(study: dict, name: str, f) -> dict[str, float]:
    """numpy OSA and free run of the test half = `airmotor predict`'s; returns numpy's MSEs."""
    model = study["models"][name]["model"]
    u, y = study["u"][CUT:], study["y"][CUT:]
    n0 = max_lag(model)
    out = {}
    for mode in ("osa", "free-run"):
        ours = simulate(model, f, u, y, mode)
        measured, theirs = predicted(study, name, mode)
        np.testing.assert_array_equal(measured, y, err_msg="the measured column is the data")
        np.testing.assert_array_equal(theirs[:n0], y[:n0], err_msg="the first max_lag samples are the measured ones")
        np.testing.assert_allclose(theirs[n0:], ours[n0:], rtol=RTOL, atol=ATOL, err_msg=f"{name} {mode}")
        out[mode] = mse(y, ours, n0)
    return out


# --- tests -------------------------------------------------------------------------------------


def test_data_are_what_the_docstring_says(study: dict) -> None:
    u, y = study["u"], study["y"]
    assert set(np.unique(u)) == set(range(LEVELS))
    assert 0.0 - 0.05 < y.min() and y.max() < 1.3
    # The dead band and the saturation matter: levels 0 .. 3 give no drive, 8 .. 10 all the full drive.
    assert np.mean(u <= 3) > 0.2 and np.mean(u >= 8) > 0.15


def test_grnn_stores_the_scaled_estimation_set(study: dict) -> None:
    entry = identified(study, "grnn", GRNN_SPEC)
    model = entry["model"]
    assert model["kind"] == "grnn"
    assert lags_of(model) == (1, 2, 1, 0)
    net = model["network"]["grnn"]
    assert net["spread"] == 0.7
    x, target = design(model, study["u"][:CUT], study["y"][:CUT])
    np.testing.assert_allclose(np.array(net["samples"]), x, rtol=EXACT, atol=EXACT)
    np.testing.assert_allclose(np.array(net["targets"]), target, rtol=EXACT, atol=EXACT)
    # --normalize: the estimation half spans [-1, 1] in scaled units.
    np.testing.assert_allclose([x[:, 0].min(), x[:, 0].max()], [-1, 1], atol=0.05)


def test_grnn_predictions_equal_numpy(study: dict) -> None:
    entry = identified(study, "grnn", GRNN_SPEC)
    model = entry["model"]
    net = model["network"]["grnn"]
    ours = check_predictions(study, "grnn", grnn_map(net))
    test = entry["report"]["test"]
    np.testing.assert_allclose(test["osa"]["mse"], ours["osa"], rtol=RTOL)
    np.testing.assert_allclose(test["mpo"]["mse"], ours["free-run"], rtol=RTOL)


@pytest.mark.parametrize("name", list(RBF_SPECS))
def test_rbf_weights_are_the_least_squares_solution(study: dict, name: str) -> None:
    entry = identified(study, name, RBF_SPECS[name])
    model = entry["model"]
    assert model["kind"] == "rbf"
    assert lags_of(model) == (2, 2, 1, 0)
    net = model["network"]["rbf"]
    centres, spreads = np.array(net["centres"], dtype=float), np.array(net["spreads"], dtype=float)
    assert centres.shape == (8, 4) and spreads.shape == (8,)
    x, target = design(model, study["u"][:CUT], study["y"][:CUT])
    a = np.column_stack([gaussian(x, centres, spreads), np.ones(len(x))])
    theta, *_ = np.linalg.lstsq(a, target, rcond=None)
    cond = np.linalg.cond(a)
    saved = np.append(np.array(net["weights"], dtype=float), net["bias"])
    tol = RTOL * max(1.0, cond / 1e4) * np.abs(theta).max()
    np.testing.assert_allclose(saved, theta, rtol=0, atol=tol, err_msg=f"{name}: design condition {cond:.3g}")


@pytest.mark.parametrize("name", list(RBF_SPECS))
def test_rbf_predictions_equal_numpy(study: dict, name: str) -> None:
    entry = identified(study, name, RBF_SPECS[name])
    ours = check_predictions(study, name, rbf_map(entry["model"]["network"]["rbf"]))
    np.testing.assert_allclose(entry["report"]["test"]["mpo"]["mse"], ours["free-run"], rtol=RTOL)


def sysidentpy_free_run_mse(study: dict) -> float:
    from sysidentpy.basis_function import Polynomial
    from sysidentpy.model_structure_selection import FROLS
    from sysidentpy.parameter_estimation import LeastSquares

    u = study["u"].astype(float).reshape(-1, 1)  # float: SysIdentPy truncates integer inputs
    y = study["y"].reshape(-1, 1)
    frols = FROLS(
        order_selection=False, n_terms=10, ylag=2, xlag=2, estimator=LeastSquares(),
        basis_function=Polynomial(degree=2), model_type="NARMAX",
    )  # fmt: skip
    frols.fit(X=u[:CUT], y=y[:CUT])
    assert frols.final_model.shape[0] == 10
    yhat = frols.predict(X=u[CUT:], y=y[CUT:])[:, 0]
    assert len(yhat) == N - CUT
    np.testing.assert_array_equal(yhat[:2], y[CUT : CUT + 2, 0])
    return mse(study["y"][CUT:], yhat, 2)


def test_our_nonlinear_models_beat_sysidentpy_in_free_run(study: dict) -> None:
    theirs = sysidentpy_free_run_mse(study)
    specs = {"poly": POLY_SPEC, "anfis": ANFIS_SPEC, **RBF_SPECS}
    ours = {name: identified(study, name, spec)["report"]["test"]["mpo"]["mse"] for name, spec in specs.items()}
    best = min(ours, key=ours.get)
    listed = ", ".join(f"{k} {v:.6g}" for k, v in ours.items())
    print(f"\nfree-run test MSE: SysIdentPy FROLS {theirs:.6g}; ours {listed}")
    assert ours[best] <= theirs, f"best of ours {best} {ours[best]:.6g} > SysIdentPy {theirs:.6g}: {ours}"
    # The same model class and selection method: our FROLS works in scaled units and may pick
    # other terms, but a polynomial much worse than SysIdentPy's would be a selection bug.
    assert ours["poly"] <= 1.25 * theirs, f"poly {ours['poly']:.6g} vs SysIdentPy {theirs:.6g}"
