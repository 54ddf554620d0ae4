"""Writes the ``## Nonlinear identification`` section of BENCHMARKS.md from one benchmark
session: criterion's medians for sysid/benches/narx_ols.rs, narx_anfis.rs and narx_grnn_mlp.rs
(target/criterion/**/new/estimates.json) next to the JSON of benches/peers_narx.py (SysIdentPy
FROLS, anfis-toolbox, numpy GRNN, scikit-learn MLPRegressor), with the machine they ran on.
Run by benches/run.sh after benches/report.py; refuses results older than --since (the
session's start), so every figure comes from the same session.

The section is replaced in place if BENCHMARKS.md already has it (from its heading to the
next ``## `` heading or the end of the file), else appended at the end; the rest of the file is
left untouched, so the narx part can be rerun on its own.

Usage: ``python benches/report_narx.py --peers PEERS_NARX.json --criterion DIR --since EPOCH
[--criterion-load "L1 L5 L15"] [--out FILE]`` (``--criterion-load``: /proc/loadavg's first three
fields, read before the narx criterion runs)
"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from report import (  # noqa: E402
    ROOT,
    command,
    cpu_model,
    criterion_median,
    fmt_load,
    fmt_time,
    goal,
    load_json,
    load_note,
    parse_load,
    write_section,
)

HEADING = "## Nonlinear identification"

# The goals.
GOAL_OLS_S = 50e-3  # ols_select at N = 1e5, 35 candidates
GOAL_ANFIS_S = 0.5e-3  # one hybrid epoch at N = 500, 9 rules
OLS_SIZES = (500, 100_000)
OLS_CANDIDATES = 35
OLS_TERMS = 10
ROWS = 500  # ANFIS, GRNN and MLP benchmarks
LOAD_NOTE = 1.5  # a load average above this is noted: the figures are then noisier


def fmt_n(n: int) -> str:
    return f"{n:,}" if n < 100_000 else f"{n:.0e}".replace("e+0", "e")


def ratio(peer: float, rust: float) -> str:
    return f"{peer / rust:,.1f}x"


def section(criterion: Path, since: float, peers: dict, criterion_load: list[float] | None) -> list[str]:
    meta, res = peers["meta"], peers["results"]

    def rust(bench_id: str) -> float:
        return criterion_median(criterion, bench_id, since)

    def peer(key: str) -> float:
        if key not in res:
            sys.exit(f"{key} missing from the peers' JSON: rerun benches/peers_narx.py")
        return res[key]["median_s"]

    loads = {"before the criterion runs": criterion_load, "before the peers": meta.get("load_average_start"),
             "after the peers": meta.get("load_average_end")}  # fmt: skip
    try:
        loads["report"] = [round(v, 2) for v in os.getloadavg()]
    except OSError:
        pass
    peak = max((max(load[:2]) for load in loads.values() if load), default=0.0)  # 1 and 5 min
    dirty = command("git", "status", "--porcelain", "--", "runner", "benches")
    commit = command("git", "rev-parse", "--short", "HEAD") + (" + uncommitted changes" if dirty not in ("", "unknown") else "")

    lines = [
        "",
        HEADING,
        "",
        "The NARX trainers of `sysid/src/estimate/narx/` through the library API (criterion,",
        "`sysid/benches/narx_ols.rs`, `narx_anfis.rs`, `narx_grnn_mlp.rs`, `--warm-up-time 1",
        "--measurement-time 3`, median of the samples) next to Python peers doing the same job on",
        "the same data, rebuilt bit for bit from the benchmarks' splitmix64 streams",
        "(`benches/peers_narx.py`: median of repeated runs after one warm-up run), in the same",
        "session. Ratio = peer median / Rust median (below 1x: the peer is faster). Timings are not",
        "tests: these are figures of one run on a shared machine.",
        "",
        "### Machine and session",
        "",
        f"- date: {dt.datetime.now(dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}",
        f"- CPU: {meta.get('machine') or cpu_model()}, {meta.get('cpus', os.cpu_count())} cores (shared machine)",
        f"- OS: {meta.get('os', 'unknown')}; rustc: {command('rustc', '--version')}",
        "- load average (1 / 5 / 15 min): "
        + "; ".join(f"{where}: {fmt_load(load)}" for where, load in loads.items()),
        f"- Python {meta['python']}, numpy {meta['numpy']}, scipy {meta.get('scipy', 'unknown')}, SysIdentPy"
        f" {meta['sysidentpy']}, anfis-toolbox {meta['anfis_toolbox']}, scikit-learn"
        f" {meta.get('scikit_learn', 'unknown')}; OpenBLAS threads: {meta.get('openblas_threads') or 'default'}",
        f"- code: {commit}",
    ]
    lines += load_note(peak, LOAD_NOTE)

    # OLS term selection.
    ols = {n: rust(f"ols_select/{n}") for n in OLS_SIZES}
    lines += [
        "",
        "### OLS term selection (polynomial NARX, RBF centres)",
        "",
        f"Job: n rows of the bilinear system of `narx_ols.rs` (ny = 3, nu = 4, nk = 1: 7 regressors),",
        f"{OLS_CANDIDATES} candidate columns (the 7 regressors and their 28 products `x_i x_j`, i <= j; no",
        f"constant), exactly {OLS_TERMS} terms selected (tolerance 0) and their weights; the candidate matrix",
        "built before the clock. Rust: `narx::ols::forward_select`. Peer: SysIdentPy's FROLS ERR loop",
        "(`FROLS.error_reduction_ratio`) on the same 35 columns with the term count fixed, then",
        "`LeastSquares().optimize`; and SysIdentPy's whole `FROLS(n_terms=10, ...).fit`, which builds its",
        "lagged and candidate matrices inside the clock and selects among 36 candidates (a constant too).",
        "",
        f"| N | Rust `ols_select` | SysIdentPy ERR + LS, 35 cand. | ratio | SysIdentPy `FROLS.fit`, 36 cand. | ratio"
        f" | goal (N = 1e5 <= {GOAL_OLS_S * 1e3:g} ms) |",
        "|---:|---:|---:|---:|---:|---:|---|",
    ]
    for n in OLS_SIZES:
        select, fit = peer(f"frols_select35/{n}"), peer(f"frols_fit/{n}")
        verdict = goal(ols[n] <= GOAL_OLS_S) if n == 100_000 else "-"
        lines.append(
            f"| {fmt_n(n)} | {fmt_time(ols[n])} | {fmt_time(select)} | {ratio(select, ols[n])} | {fmt_time(fit)}"
            f" | {ratio(fit, ols[n])} | {verdict} |"
        )
    same_terms = res.get("frols_select35/100000", {}).get("terms")
    lines += [
        "",
        f"SysIdentPy's ERR loop at N = 1e5 selected the candidate columns {same_terms} (0-based, in",
        "selection order; its fit explains the data to the noise level, checked). Rust only: `rbf_fit/ols/500` (`narx::rbf::fit`, spec `rbf:` defaults: OLS centre",
        f"selection among the 500 training rows, 10 Gaussian units) {fmt_time(rust('rbf_fit/ols/500'))}.",
    ]

    # ANFIS.
    epoch, toolbox = rust(f"anfis_epoch/{ROWS}"), peer(f"anfis_hybrid_epoch/{ROWS}")
    lines += [
        "",
        "### ANFIS hybrid epoch",
        "",
        f"Job: one hybrid-learning epoch of a first-order Sugeno ANFIS, 2 inputs x 3 Gaussian MFs = 9",
        f"rules (27 consequents), on N = {ROWS} rows of `y = sin(pi x1) x2`, every epoch from the same",
        "initial premises. Rust (`anfis_epoch/500`): forward pass, consequents by Householder least",
        "squares, analytic premise gradient, step. Peer: anfis-toolbox `HybridTrainer.train_step` on",
        "the whole batch (consequents by normal equations with a 1e-6 ridge, one gradient step of 0.01).",
        "",
        f"| job | Rust | anfis-toolbox | ratio | goal (<= {GOAL_ANFIS_S * 1e3:g} ms) |",
        "|---|---:|---:|---:|---|",
        f"| one epoch, N = {ROWS}, 9 rules | {fmt_time(epoch)} | {fmt_time(toolbox)} | {ratio(toolbox, epoch)}"
        f" | {goal(epoch <= GOAL_ANFIS_S)} |",
        "",
        f"Rust only: `anfis_fit/500` (`anfis::fit`, 100 epochs, initialisation and best model kept)"
        f" {fmt_time(rust(f'anfis_fit/{ROWS}'))}.",
    ]

    # GRNN.
    loo, numpy_loo, numpy_given = rust(f"grnn_loo/{ROWS}"), peer(f"grnn_loo/{ROWS}"), peer(f"grnn_loo_given_d2/{ROWS}")
    lines += [
        "",
        "### GRNN leave-one-out",
        "",
        f"Job: the leave-one-out MSE of a GRNN at spread {res[f'grnn_loo/{ROWS}'].get('spread', 0.3):g} on the",
        f"N = {ROWS} rows of `narx_grnn_mlp.rs` (4 regressors): pairwise squared distances, each row's",
        "nearest other row, the leave-one-out prediction of every row. Peer: the same in numpy (one",
        "matrix product for the distances, a 500 x 500 exponential). No goal set.",
        "",
        "| job | Rust | numpy | ratio |",
        "|---|---:|---:|---:|",
        f"| `grnn_loo/{ROWS}`: distances + LOO MSE | {fmt_time(loo)} | {fmt_time(numpy_loo)} | {ratio(numpy_loo, loo)} |",
        "",
        f"numpy with the distances given (what each further spread of a search costs): {fmt_time(numpy_given)}.",
        f"Rust only: `grnn_fit_loo/500` (`grnn::fit`, spread by leave-one-out: 30 grid spreads, 20",
        f"golden-section evaluations, distances once) {fmt_time(rust(f'grnn_fit_loo/{ROWS}'))}.",
    ]

    # MLP.
    adam, lm = rust(f"mlp_adam/{ROWS}"), rust(f"mlp_lm/{ROWS}")
    sk_adam, sk_lbfgs = res[f"sklearn_mlp_adam/{ROWS}"], res[f"sklearn_mlp_lbfgs/{ROWS}"]
    lines += [
        "",
        "### MLP training",
        "",
        f"Job: a 4-10-1 network (tanh hidden layer, linear output: 61 weights) trained on the same",
        f"N = {ROWS} rows for 50 epochs, no validation, no early stop, no weight decay. Peer:",
        "scikit-learn `MLPRegressor(hidden_layer_sizes=(10,), activation=\"tanh\", alpha=0)`, the whole",
        "`fit` call. The initial weights differ (Nguyen-Widrow from the project's generator vs",
        "Glorot), so the work is the same but not the numbers; the training MSEs are given only to",
        "show that both trained.",
        "",
        "| job | Rust | scikit-learn | ratio |",
        "|---|---:|---:|---:|",
        f"| Adam, 50 epochs x 8 minibatches of 64, lr 1e-3 (`mlp_adam/500` vs `solver=\"adam\"`) | {fmt_time(adam)}"
        f" | {fmt_time(sk_adam['median_s'])} | {ratio(sk_adam['median_s'], adam)} |",
        f"| second order, 50 iterations: Rust Levenberg-Marquardt (`mlp_lm/500`) vs scikit-learn"
        f" L-BFGS (`solver=\"lbfgs\"`, {sk_lbfgs['iterations']} iterations run) | {fmt_time(lm)}"
        f" | {fmt_time(sk_lbfgs['median_s'])} | {ratio(sk_lbfgs['median_s'], lm)} |",
        "",
        "**L-BFGS is not LM**: scikit-learn has no Levenberg-Marquardt. LM forms the 500 x 61 Jacobian",
        "and factors it (QR) every epoch, plus trial steps; L-BFGS-B uses the gradient alone and a",
        "low-rank curvature estimate, so an iteration is far cheaper and does less. The second row is",
        "the nearest available peer, not the same algorithm: read its ratio as indicative only.",
        f"Peers' training MSE after fitting: Adam {sk_adam['train_mse']:.2e}, L-BFGS {sk_lbfgs['train_mse']:.2e}.",
        "No goal set for GRNN or MLP.",
        "",
        "Reproduce the section alone: `cargo bench -p airmotor-sysid --bench narx_ols` (and",
        "`narx_anfis`, `narx_grnn_mlp`) `-- --warm-up-time 1 --measurement-time 3`, then",
        "`.venv/bin/python benches/peers_narx.py --json target/bench/peers_narx.json` and",
        "`.venv/bin/python benches/report_narx.py --peers target/bench/peers_narx.json --criterion",
        "target/criterion --since EPOCH` (EPOCH: the session's start, `date +%s`); `bash benches/run.sh`",
        "runs it with everything else.",
        "",
    ]
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--peers", type=Path, required=True, help="benches/peers_narx.py's JSON")
    parser.add_argument("--criterion", type=Path, required=True)
    parser.add_argument("--since", type=float, required=True, help="session start (Unix time)")
    parser.add_argument("--criterion-load", help="the 1, 5, 15 min load averages before the narx criterion runs")
    parser.add_argument("--out", type=Path, default=ROOT / "BENCHMARKS.md")
    args = parser.parse_args()
    criterion_load = parse_load(args.criterion_load)
    new = section(args.criterion, args.since, load_json(args.peers, args.since), criterion_load)
    write_section(args.out, new, HEADING)


if __name__ == "__main__":
    main()
