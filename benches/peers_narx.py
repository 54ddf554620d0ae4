"""Python peers of the NARX benchmarks (sysid/benches/narx_ols.rs, narx_anfis.rs,
narx_grnn_mlp.rs): the same problems on the same data, timed in the same session.

Data of the two FROLS figures (``narx_ols.rs``'s, bit for bit: its splitmix64 stream, seed 1,
and its arithmetic in its order): ``n + 4`` samples of the bilinear system

    y(t) = 0.6 y(t-1) - 0.2 y(t-2) + 0.5 u(t-1) + 0.3 u(t-2) - 0.2 y(t-1) u(t-1)
           + 0.1 u(t-1)^2 + e(t),

``u`` uniform on [-1, 1) (the first n + 4 draws), ``e = 0.07 * (uniform on [-0.5, 0.5))`` (the
next draws, for t = 3 ..), ``y(0..3) = 0``; the NARX design ny = 3, nu = 4, nk = 1: n rows
(t = 4 .. n + 3) of ``x = [y(t-1), y(t-2), y(t-3), u(t-1) .. u(t-4)]``, target ``y(t)``.

- ``frols_select35/n`` (n = 500, 100,000): SysIdentPy 0.9.0's FROLS forward selection
  (``FROLS.error_reduction_ratio``, its ERR loop) over exactly the Rust benchmark's 35
  candidate columns (the 7 regressors, then the 28 products ``x_i x_j``, i <= j, row-major; no
  constant), 10 terms, followed by the batch least-squares estimate of the 10 weights
  (``LeastSquares().optimize``); the candidate matrix is built before the clock starts, as in
  ``ols_select/n``. The same job as ``narx::ols::forward_select``.
- ``frols_fit/n``: the whole ``FROLS(order_selection=False, n_terms=10, ylag=3, xlag=4,
  basis_function=Polynomial(degree=2), estimator=LeastSquares()).fit(X=u, y=y)`` call on the
  n + 4 samples: SysIdentPy builds its lagged and candidate matrices inside the clock, and its
  polynomial basis always includes the constant, so it selects among 36 candidates (the same
  35 and a constant). What a user of SysIdentPy runs.
- ``anfis_hybrid_epoch/500`` (``narx_anfis.rs``'s ``anfis_epoch/500``): anfis-toolbox 0.2.2, one
  epoch of its hybrid learning (Jang's: the 27 consequents by least squares, here its normal
  equations with a 1e-6 ridge, then one gradient step of 0.01 on the membership functions;
  ``HybridTrainer.train_step`` on the whole batch) of a first-order Sugeno ANFIS with 2 inputs
  x 3 Gaussian membership functions = 9 rules, every measured epoch from the same initial
  premises (a fresh copy of the model, made outside the clock). Data: 500 rows, splitmix64
  seeded with 1, each draw ``v = (next >> 11) / 2^53``; row r takes ``x1 = 2v - 1`` then
  ``x2 = 2v - 1`` (two consecutive draws); target ``y = sin(pi x1) x2``; MF centres -1, 0, 1
  on each input, ``sigma = 0.5 / sqrt(2 ln 2)`` (neighbours cross at 0.5).
- ``grnn_loo/500`` (``narx_grnn_mlp.rs``'s ``grnn_loo/500``): a GRNN's leave-one-out MSE at
  spread 0.3, written with numpy: the pairwise squared distances (one matrix product,
  ``|x_i|^2 + |x_j|^2 - 2 x_i.x_j``, clipped at 0), each row's nearest other row, the weights
  ``exp(-b^2 (d^2 - d_min^2))`` with ``b = 0.8326 / spread`` and the diagonal zeroed (the Rust
  code's shifted exponent), the normalised weighted sums and the MSE, all inside the clock;
  ``grnn_loo_given_d2/500`` is the same with the distances computed once, outside (what each
  further spread of a spread search costs). Data: 502 samples; splitmix64 seeded with 1,
  ``centred() = (next >> 11) / 2^53 - 0.5``; ``u`` is made of runs (``len = 1 + next % 4``,
  ``level = 2 centred()``, the level repeated ``len`` times, the last run cut at 502); then
  ``y[0] = y[1] = 0`` and for t = 2 .. 501, in order,
  ``y[t] = 0.6 y[t-1] - 0.2 y[t-2] + 0.8 tanh(1.5 u[t-1]) + 0.3 u[t-2] y[t-1] + 0.1 centred()``;
  500 rows (t = 2 .. 501) of ``[y(t-1), y(t-2), u(t-1), u(t-2)]``, target ``y(t)``, no scaling.
- ``sklearn_mlp_adam/500`` (``narx_grnn_mlp.rs``'s ``mlp_adam/500``): scikit-learn's
  ``MLPRegressor(hidden_layer_sizes=(10,), activation="tanh", solver="adam", batch_size=64,
  learning_rate_init=1e-3, max_iter=50, alpha=0, tol=0, n_iter_no_change=1000,
  random_state=1).fit(x, y)`` on the GRNN's 500 rows: the same network (4 inputs, 10 tanh
  units, one linear output: 61 weights), 50 epochs of shuffled minibatches of 64 (8 steps per
  epoch), Adam (0.9, 0.999, 1e-8), no weight decay, no early stop (asserted: 50 epochs run).
  Its loss is half the MSE and its initial weights are Glorot's, not Nguyen-Widrow's: the same
  work, not the same numbers.
- ``sklearn_mlp_lbfgs/500`` (the nearest peer of ``mlp_lm/500``, which is Levenberg-Marquardt:
  scikit-learn has no LM): the same ``MLPRegressor`` with ``solver="lbfgs", max_iter=50``, i.e.
  scipy's L-BFGS-B for at most 50 iterations (each one or more loss-and-gradient evaluations
  over all 500 rows; ``max_fun`` left at 15000). A quasi-Newton method on the gradient alone,
  where LM forms and factors the 500 x 61 Jacobian every epoch: a different algorithm doing a
  comparable job (full-batch second-order-like training for 50 iterations), so its ratio is
  indicative only. The iterations it ran are recorded.

Medians of repeated runs after one warm-up run (``time.perf_counter``). OpenBLAS runs on one
thread (``OPENBLAS_NUM_THREADS=1`` unless set otherwise), like the Rust code. Writes JSON
(``--json``: medians in seconds, runs, the machine, its load average at the start and the end,
and the peers' versions) and prints a table.
Run with the project's venv: ``.venv/bin/python benches/peers_narx.py --json out.json``
(about a minute).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import statistics
import time
from importlib.metadata import version

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402  (after the thread setting, which numpy reads on import)
from report import load_average, machine  # noqa: E402  (benches/ is on sys.path)

OLS_SIZES = (500, 100_000)
TERMS = 10
GOLDEN = np.uint64(0x9E3779B97F4A7C15)
MASK64 = (1 << 64) - 1


def median_time(fn, runs: int) -> float:
    """Median wall time of `runs` calls after one warm-up call (seconds)."""
    fn()
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def splitmix_centred(seed: int, count: int, skip: int = 0) -> np.ndarray:
    """Draws skip+1 .. skip+count of the benchmarks' splitmix64 (state = seed, then += golden
    per draw), each as uniform on [-0.5, 0.5): ``(z >> 11) / 2^53 - 0.5``."""
    k = np.arange(skip + 1, skip + count + 1, dtype=np.uint64)
    with np.errstate(over="ignore"):
        z = np.uint64(seed) + k * GOLDEN
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        z = z ^ (z >> np.uint64(31))
    return (z >> np.uint64(11)).astype(np.float64) / float(1 << 53) - 0.5


def splitmix_scalar(seed: int, draw: int) -> float:
    """Draw number `draw` (1-based) in plain Python integers: checks the vectorised one."""
    z = (seed + draw * 0x9E3779B97F4A7C15) & MASK64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
    z ^= z >> 31
    return (z >> 11) / float(1 << 53) - 0.5


def bilinear(n: int) -> tuple[np.ndarray, np.ndarray]:
    """narx_ols.rs's n + 4 samples (u, y)."""
    length = n + 4
    u = 2.0 * splitmix_centred(1, length)
    noise = splitmix_centred(1, length - 3, skip=length)
    assert u[-1] == 2.0 * splitmix_scalar(1, length) and noise[0] == splitmix_scalar(1, length + 1)
    y = [0.0] * length
    uu = u.tolist()
    for t in range(3, length):
        y[t] = (
            0.6 * y[t - 1] - 0.2 * y[t - 2] + 0.5 * uu[t - 1] + 0.3 * uu[t - 2]
            - 0.2 * y[t - 1] * uu[t - 1]
            + 0.1 * uu[t - 1] * uu[t - 1]
            + 0.07 * noise[t - 3]
        )  # fmt: skip
    return u, np.array(y)


def narx_design(u: np.ndarray, y: np.ndarray, ny: int, nu: int, nk: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows [y(t-1) .. y(t-ny), u(t-nk) .. u(t-nk-nu+1)], t = max_lag .. len-1."""
    lag = max(ny, nk + nu - 1)
    n = len(y)
    cols = [y[lag - i : n - i] for i in range(1, ny + 1)]
    cols += [u[lag - nk - j : n - nk - j] for j in range(nu)]
    return np.column_stack(cols), y[lag:]


def candidates35(x: np.ndarray) -> np.ndarray:
    """x1 .. x7, then x_i x_j for i <= j in row-major order (narx_ols.rs's order)."""
    d = x.shape[1]
    cols = [x[:, i] for i in range(d)]
    cols += [x[:, i] * x[:, j] for i in range(d) for j in range(i, d)]
    return np.column_stack(cols)


def bench_frols(results: dict) -> None:
    from sysidentpy.basis_function import Polynomial
    from sysidentpy.model_structure_selection import FROLS
    from sysidentpy.parameter_estimation import LeastSquares

    def frols() -> FROLS:
        return FROLS(
            order_selection=False, n_terms=TERMS, ylag=3, xlag=4, estimator=LeastSquares(),
            basis_function=Polynomial(degree=2), model_type="NARMAX",
        )  # fmt: skip

    for n in OLS_SIZES:
        u, y = bilinear(n)
        x, target = narx_design(u, y, 3, 4, 1)
        assert x.shape == (n, 7)
        p = candidates35(x)
        assert p.shape == (n, 35)
        yc = y.reshape(-1, 1)
        selector = frols()  # max_lag 4: error_reduction_ratio scores y[4:], the design's rows
        assert selector.max_lag == 4

        def select() -> np.ndarray:
            _, piv, psi = selector.error_reduction_ratio(p, yc, TERMS)
            return piv[:TERMS], LeastSquares().optimize(psi, target.reshape(-1, 1))

        piv, theta = select()
        # The selection explains the data (the noise has std 0.02).
        assert np.sqrt(np.mean((p[:, piv] @ theta[:, 0] - target) ** 2)) < 0.03

        def fit() -> None:
            frols().fit(X=u.reshape(-1, 1), y=yc)

        runs = 21 if n <= 1000 else 7
        results[f"frols_select35/{n}"] = {"median_s": median_time(select, runs), "runs": runs,
                                          "terms": [int(i) for i in piv]}  # fmt: skip
        results[f"frols_fit/{n}"] = {"median_s": median_time(fit, runs), "runs": runs}


ANFIS_ROWS = 500
ANFIS_STEP = 0.01
GRNN_ROWS = 500
GRNN_SPREAD = 0.3


class SplitMix:
    """The benchmarks' splitmix64 generator, one draw at a time (Python integers)."""

    def __init__(self, seed: int) -> None:
        self.state = seed

    def next_u64(self) -> int:
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK64
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        return z ^ (z >> 31)

    def unit(self) -> float:
        """[0, 1)."""
        return (self.next_u64() >> 11) / float(1 << 53)

    def centred(self) -> float:
        """[-0.5, 0.5)."""
        return self.unit() - 0.5


def anfis_data(n: int) -> tuple[np.ndarray, np.ndarray]:
    """narx_anfis.rs's rows: x1, x2 uniform on [-1, 1) (consecutive draws), y = sin(pi x1) x2."""
    rng = SplitMix(1)
    x = np.array([[2.0 * rng.unit() - 1.0, 2.0 * rng.unit() - 1.0] for _ in range(n)])
    return x, np.sin(np.pi * x[:, 0]) * x[:, 1]


def bench_anfis(results: dict) -> None:
    import copy

    from anfis_toolbox.membership import GaussianMF
    from anfis_toolbox.model import TSKANFIS
    from anfis_toolbox.optim import HybridTrainer

    x, y = anfis_data(ANFIS_ROWS)
    target = y.reshape(-1, 1)
    sigma = 0.5 / np.sqrt(2.0 * np.log(2.0))
    fresh = TSKANFIS({name: [GaussianMF(mean=c, sigma=sigma) for c in (-1.0, 0.0, 1.0)] for name in ("x1", "x2")})
    assert fresh.n_rules == 9
    np.testing.assert_allclose(GaussianMF(mean=0.0, sigma=sigma).forward(np.array([0.5])), 0.5)
    trainer = HybridTrainer(learning_rate=ANFIS_STEP, epochs=1)
    runs = 51
    times = []
    for k in range(runs + 1):  # the first is the warm-up
        model = copy.deepcopy(fresh)
        t0 = time.perf_counter()
        loss, _ = trainer.train_step(model, x, target, None)
        if k:
            times.append(time.perf_counter() - t0)
    results[f"anfis_hybrid_epoch/{ANFIS_ROWS}"] = {
        "median_s": statistics.median(times), "runs": runs, "epoch_mse": float(loss),
    }  # fmt: skip


def grnn_data() -> tuple[np.ndarray, np.ndarray]:
    """narx_grnn_mlp.rs's 500-row design."""
    n = GRNN_ROWS + 2
    rng = SplitMix(1)
    u: list[float] = []
    while len(u) < n:
        length = 1 + rng.next_u64() % 4
        level = 2.0 * rng.centred()
        u.extend([level] * min(length, n - len(u)))
    y = [0.0] * n
    for t in range(2, n):
        y[t] = (
            0.6 * y[t - 1] - 0.2 * y[t - 2]
            + 0.8 * math.tanh(1.5 * u[t - 1])
            + 0.3 * u[t - 2] * y[t - 1]
            + 0.1 * rng.centred()
        )  # fmt: skip
    x, target = narx_design(np.array(u), np.array(y), 2, 2, 1)
    assert x.shape == (GRNN_ROWS, 4)
    return x, target


def pairwise_d2(x: np.ndarray) -> np.ndarray:
    """Squared distances |x_i|^2 + |x_j|^2 - 2 x_i.x_j (one matrix product), clipped at 0."""
    sq = (x * x).sum(axis=1)
    return np.maximum(sq[:, None] + sq[None, :] - 2.0 * (x @ x.T), 0.0)


def grnn_loo_mse(x: np.ndarray, t: np.ndarray, spread: float, d2: np.ndarray | None = None) -> float:
    """Leave-one-out MSE of a GRNN on (x, t), the exponent shifted by each row's nearest other row."""
    if d2 is None:
        d2 = pairwise_d2(x)
    others = d2.copy()
    np.fill_diagonal(others, np.inf)
    nearest = others.min(axis=1)
    b = 0.8326 / spread
    w = np.exp(-(b * b) * (others - nearest[:, None]))  # exp(-inf) = 0 on the diagonal
    yhat = (w @ t) / w.sum(axis=1)
    return float(np.mean((t - yhat) ** 2))


def bench_grnn(results: dict) -> None:
    x, target = grnn_data()
    d2 = pairwise_d2(x)
    np.testing.assert_allclose(d2, ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=2), atol=1e-12)
    # The shift changes nothing but the rounding: the plain formula gives the same MSE.
    w = np.exp(-((0.8326 / GRNN_SPREAD) ** 2) * d2)
    np.fill_diagonal(w, 0.0)
    plain = float(np.mean((target - (w @ target) / w.sum(axis=1)) ** 2))
    loo = grnn_loo_mse(x, target, GRNN_SPREAD)
    np.testing.assert_allclose(loo, plain, rtol=1e-9)
    runs = 101
    results[f"grnn_loo/{GRNN_ROWS}"] = {
        "median_s": median_time(lambda: grnn_loo_mse(x, target, GRNN_SPREAD), runs), "runs": runs,
        "spread": GRNN_SPREAD, "loo_mse": loo,
    }  # fmt: skip
    results[f"grnn_loo_given_d2/{GRNN_ROWS}"] = {
        "median_s": median_time(lambda: grnn_loo_mse(x, target, GRNN_SPREAD, d2), runs), "runs": runs,
    }  # fmt: skip


MLP_ROWS = 500
MLP_EPOCHS = 50


def bench_mlp(results: dict) -> None:
    import warnings

    from sklearn.exceptions import ConvergenceWarning
    from sklearn.neural_network import MLPRegressor

    x, target = grnn_data()  # narx_grnn_mlp.rs's rows, shared by its GRNN and MLP benchmarks
    assert x.shape == (MLP_ROWS, 4)
    common = dict(hidden_layer_sizes=(10,), activation="tanh", alpha=0.0, max_iter=MLP_EPOCHS, random_state=1)
    solvers = {
        "adam": dict(solver="adam", batch_size=64, learning_rate_init=1e-3, shuffle=True, tol=0.0,
                     n_iter_no_change=1000, early_stopping=False),
        "lbfgs": dict(solver="lbfgs"),
    }  # fmt: skip
    runs = 11
    with warnings.catch_warnings():
        # Stopping at the iteration limit is the point: no ConvergenceWarning on stderr.
        warnings.simplefilter("ignore", ConvergenceWarning)
        for name, options in solvers.items():
            last: list[MLPRegressor] = []

            def fit() -> None:
                last[:] = [MLPRegressor(**common, **options).fit(x, target)]

            median = median_time(fit, runs)
            model = last[0]
            weights = sum(w.size for w in model.coefs_) + sum(b.size for b in model.intercepts_)
            assert weights == 61, weights
            if name == "adam":
                assert model.n_iter_ == MLP_EPOCHS and len(model.loss_curve_) == MLP_EPOCHS, model.n_iter_
            mse = float(np.mean((model.predict(x) - target) ** 2))
            results[f"sklearn_mlp_{name}/{MLP_ROWS}"] = {
                "median_s": median, "runs": runs, "iterations": int(model.n_iter_), "weights": weights,
                "train_mse": mse,
            }  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="write the medians here")
    args = parser.parse_args()
    results: dict[str, dict] = {}
    load_start = load_average()
    bench_frols(results)
    bench_anfis(results)
    bench_grnn(results)
    bench_mlp(results)
    meta = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "sysidentpy": version("sysidentpy"),
        "anfis_toolbox": version("anfis-toolbox"),
        "scikit_learn": version("scikit-learn"),
        "scipy": version("scipy"),
        "openblas_threads": os.environ.get("OPENBLAS_NUM_THREADS"),
        **machine(load_start),
    }
    for name, r in results.items():
        print(f"{name:28s} {r['median_s'] * 1e3:12.3f} ms  (median of {r['runs']})")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"meta": meta, "results": results}, fh, indent=1)


if __name__ == "__main__":
    main()
