"""Writes the ``## Identification and validation`` section of BENCHMARKS.md from one benchmark
session: criterion's medians for sysid/benches/identify.rs and sysid/benches/validate.rs
(target/criterion/**/new/estimates.json) next to the JSON of benches/peers_identify.py (numpy
``lstsq``, numpy and plain-Python RLS loops) and benches/peers_validate.py (the five correlation
tests in numpy), with the machine they ran on. Run by benches/run.sh after benches/report.py;
refuses results older than --since (the session's start), so every figure comes from the same
session.

The section is replaced in place if BENCHMARKS.md already has it (from its heading, whatever
follows ``## Identification and validation`` on that line, to the next ``## `` heading or the
end of the file), else inserted before ``## Nonlinear identification`` or appended at the end;
the rest of the file is left untouched, so this part can be rerun on its own.

Usage: ``python benches/report_identify.py --peers-identify PEERS_IDENTIFY.json
--peers-validate PEERS_VALIDATE.json --criterion DIR --since EPOCH [--criterion-load "L1 L5 L15"]
[--out FILE]`` (``--criterion-load``: /proc/loadavg's first three fields, read before the
identify and validate criterion runs)
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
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

HEADING = "## Identification and validation"
NEXT = "## Nonlinear identification"  # report_narx.py's section, which follows this one

# The goals.
GOAL_ARX_S = 10e-3  # arx::fit at N = 1e6
GOAL_RLS_S = 30e-9  # one UD update at n = 5
GOAL_CORRELATION_S = 3e-3  # the five tests at N = 1e5, L = 20
ARX_SIZES = (1_000, 10_000, 100_000, 1_000_000)
RLS_SIZES = (5, 11, 21, 35)
RLS_BATCH = 1000  # updates per criterion iteration (identify.rs's BATCH)
RLS_RUN_SAMPLES = 10_000  # rls_run/5's data
PREDICT = {"ARX(2,2,1)": "arx", "ARMAX(2,2,2,1)": "armax"}
LOAD_NOTE = 1.5  # a load average above this is noted: the figures are then noisier


def fmt_n(n: int) -> str:
    return f"1e{len(str(n)) - 1}"


def ratio(peer: float, rust: float) -> str:
    r = peer / rust
    return f"{r:,.0f}x" if r >= 100 else f"{r:.1f}x"


def median_interval(directory: Path, bench_id: str) -> tuple[float, float] | None:
    """The 95 % confidence interval of criterion's median (seconds), if its estimates are there
    (call criterion_median first: it checks they are from this session)."""
    for base in (directory / bench_id, directory / bench_id.replace("/", "_")):
        path = base / "new" / "estimates.json"
        if path.is_file():
            ci = json.loads(path.read_text())["median"]["confidence_interval"]
            return ci["lower_bound"] * 1e-9, ci["upper_bound"] * 1e-9
    return None


def has_avx2() -> bool | None:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("flags"):
                return "avx2" in line.split(":", 1)[1].split()
    except OSError:
        pass
    return None


def section(criterion: Path, since: float, ident: dict, valid: dict, criterion_load: list[float] | None) -> list[str]:
    meta, res = ident["meta"], ident["results"]

    def rust(bench_id: str) -> float:
        return criterion_median(criterion, bench_id, since)

    def peer(key: str) -> float:
        if key not in res:
            sys.exit(f"{key} missing from peers_identify.py's JSON: rerun benches/peers_identify.py")
        return res[key]["median_s"]

    for key in ("reference_s", "correlate_s"):
        if key not in valid:
            sys.exit(f"{key} missing from peers_validate.py's JSON: rerun benches/peers_validate.py")

    loads = {
        "before the criterion runs": criterion_load,
        "before the identify peers": meta.get("load_average_start"),
        "after them": meta.get("load_average_end"),
        "before the validate peer": valid.get("load_average_start"),
        "after it": valid.get("load_average_end"),
    }
    try:
        loads["report"] = [round(v, 2) for v in os.getloadavg()]
    except OSError:
        pass
    peak = max((max(load[:2]) for load in loads.values() if load), default=0.0)  # 1 and 5 min
    dirty = command("git", "status", "--porcelain", "--", "runner", "benches")
    commit = command("git", "rev-parse", "--short", "HEAD") + (" + uncommitted changes" if dirty not in ("", "unknown") else "")
    numpy = meta["numpy"] if meta["numpy"] == valid["numpy"] else f"{meta['numpy']} (identify) / {valid['numpy']} (validate)"
    blas = valid.get("blas") or {}
    blas_text = (
        f"{blas.get('internal_api', 'BLAS')} {blas.get('version', '')}".strip()
        + (f" ({blas['architecture']} kernels)" if blas.get("architecture") else "")
        + f"; BLAS threads: {meta.get('openblas_threads') or 'default'} for the identify peers,"
        + f" {blas.get('num_threads', 'default')} (the default) for the validate peer unless said"
    )
    avx2 = has_avx2()

    lines = [
        "",
        HEADING,
        "",
        "The linear identification and validation kernels of `sysid/src/estimate/` and",
        "`sysid/src/validate/` through the library API (criterion, `sysid/benches/identify.rs` and",
        "`validate.rs`, `--warm-up-time 1 --measurement-time 3`, median of the samples) next to numpy",
        "and plain-Python peers doing the same work (`benches/peers_identify.py`,",
        "`benches/peers_validate.py`: median of repeated runs after one warm-up run), in the same",
        "session. The peers build data of the same kind from numpy's generator (same systems and",
        "sizes, not the same samples). Ratio = peer median / Rust median (below 1x: the peer is",
        "faster). Timings are not tests: these are figures of one run on a shared machine.",
        "",
        "### Machine and session",
        "",
        f"- date: {dt.datetime.now(dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}",
        f"- CPU: {meta.get('machine') or cpu_model()}, {meta.get('cpus', os.cpu_count())} cores (shared machine);"
        f" AVX2: {'unknown' if avx2 is None else 'yes' if avx2 else 'no'}",
        f"- OS: {meta.get('os', 'unknown')}; rustc: {command('rustc', '--version')}",
        "- load average (1 / 5 / 15 min): "
        + "; ".join(f"{where}: {fmt_load(load)}" for where, load in loads.items()),
        f"- Python {meta['python']}, numpy {numpy}, {blas_text}",
        f"- code: {commit}",
    ]
    lines += load_note(peak, LOAD_NOTE)

    # ARX least squares.
    arx = {n: rust(f"arx_fit/{n}") for n in ARX_SIZES}
    lines += [
        "",
        "### ARX least squares (n = 5 parameters), Householder QR vs numpy.linalg.lstsq",
        "",
        "Job: an ARX(2, 3, 1) fit (5 parameters) of N samples of a 2nd-order system driven by a PRBS,",
        "with noise. Rust `arx::fit`: regressors built on the fly, blocked Householder QR,",
        "back-substitution, covariance from `R^-1`. numpy: `lstsq` (LAPACK gelsd, SVD) on the",
        "regression matrix built before the clock, and the same with the matrix built by numpy",
        "slicing inside the clock (what `arx::fit` does).",
        "",
        f"| N | Rust `arx::fit` | numpy `lstsq` alone | numpy build + `lstsq` | ratio (alone, build + lstsq)"
        f" | goal (N = 1e6 <= {GOAL_ARX_S * 1e3:g} ms) |",
        "|---:|---:|---:|---:|---:|---|",
    ]
    for n in ARX_SIZES:
        alone, both = peer(f"lstsq/{n}"), peer(f"build+lstsq/{n}")
        verdict = goal(arx[n] <= GOAL_ARX_S) if n == 1_000_000 else "-"
        lines.append(
            f"| {fmt_n(n)} | {fmt_time(arx[n])} | {fmt_time(alone)} | {fmt_time(both)}"
            f" | {ratio(alone, arx[n])}, {ratio(both, arx[n])} | {verdict} |"
        )
    lines += [
        "",
        f"Goal N = 1e6 in at most {GOAL_ARX_S * 1e3:g} ms at the accuracy of QR: {goal(arx[1_000_000] <= GOAL_ARX_S)}"
        f" ({fmt_time(arx[1_000_000])}); the",
        "estimates equal `numpy.linalg.lstsq`'s to 1e-9 relative or better (checked by",
        "`tests/python/test_peers_arx_rls.py`, not timed here).",
    ]

    # RLS.
    ud = {n: rust(f"rls_update/{n}") / RLS_BATCH for n in RLS_SIZES}
    textbook = rust("rls_textbook_update/5") / RLS_BATCH
    run = rust("rls_run/5") / RLS_RUN_SAMPLES
    lines += [
        "",
        "### RLS update (Bierman UD form) vs numpy",
        "",
        "Job: one recursive least-squares update, lambda = 0.95, for n = 5, 11, 21, 35 parameters",
        "(ARX(2,3), (5,6), (10,11), (17,18)), over precomputed regressors, per update. Rust: the UD",
        f"update (`UdRls::update`), {RLS_BATCH} updates per measured iteration from a fresh state. Peers: the",
        "textbook update with numpy array operations (`P @ x`, `np.outer`), and the runner's UD",
        "algorithm in plain Python (the loop of `tests/python/test_peers_arx_rls.py`).",
        "",
        f"| n | Rust UD per update | numpy textbook loop | Python UD loop | ratios (numpy, Python UD)"
        f" | goal (n = 5 <= {GOAL_RLS_S * 1e9:g} ns) |",
        "|---:|---:|---:|---:|---:|---|",
    ]
    for n in RLS_SIZES:
        tb, py = peer(f"rls_textbook_numpy/{n}"), peer(f"rls_ud_python/{n}")
        verdict = goal(ud[n] <= GOAL_RLS_S) if n == 5 else "-"
        lines.append(
            f"| {n} | {fmt_time(ud[n])} | {fmt_time(tb)} | {fmt_time(py)} | {ratio(tb, ud[n])}, {ratio(py, ud[n])}"
            f" | {verdict} |"
        )
    lines += [
        "",
        f"Goal n = 5 in at most {GOAL_RLS_S * 1e9:g} ns: {goal(ud[5] <= GOAL_RLS_S)} ({fmt_time(ud[5])}). The Rust"
        f" textbook update for n = 5 takes {fmt_time(textbook)};",
        f"a whole `rls::run` (`rls_run/5`, {RLS_RUN_SAMPLES:,} samples) costs {fmt_time(run)} per sample",
        "(regressor building and trajectory included).",
    ]

    # Validation.
    five = rust("validate_correlation_1e5/five_tests_L20")
    interval = median_interval(criterion, "validate_correlation_1e5/five_tests_L20")
    spread = f" (95% CI of the median {interval[0] * 1e3:.2f}-{interval[1] * 1e3:.2f} ms)" if interval else ""
    predict = {
        label: (rust(f"validate_predict_1e5/{key}_osa"), rust(f"validate_predict_1e5/{key}_mpo"))
        for label, key in PREDICT.items()
    }
    runs = valid.get("repeat")
    lines += [
        "",
        f"### The five correlation tests (N = 1e5, L = {valid.get('lags', 20)}) and predictions",
        "",
        f"Job: the five Billings-Voon correlation tests (`correlation_tests`) on N = {valid.get('n', 100_000):,}"
        " input /",
        "residual samples, lags -20..20, from the raw signals (derived signals included). numpy: the",
        "reference of `tests/python/test_peers_correlation.py` (one `np.dot` per lag), and one",
        "`np.correlate` per test (the two agree to"
        f" {valid.get('max_difference', float('nan')):.0e}){f', medians of {runs} runs' if runs else ''}."
        " Rust only: one-step-ahead",
        "(OSA) and free-run (MPO) predictions (`predict`) on 100,000 samples, scaling applied and",
        "inverted.",
        "",
        f"| benchmark | median | numpy / Rust |",
        "|---|---:|---:|",
        f"| Rust, five tests | {fmt_time(five)}{spread} | 1 |",
    ]
    threads = valid.get("reference_blas_threads_s", {})
    default_threads = str(blas.get("num_threads", "default"))
    if default_threads not in threads:
        lines.append(
            f"| numpy, `np.dot` per lag, default BLAS threads ({default_threads}) | {fmt_time(valid['reference_s'])}"
            f" | {ratio(valid['reference_s'], five)} |"
        )
    for count, t in sorted(threads.items()):
        lines.append(
            f"| numpy, `np.dot` per lag, {count} BLAS thread{'s' if count != '1' else ''} | {fmt_time(t)}"
            f" | {ratio(t, five)} |"
        )
    lines.append(
        f"| numpy, `np.correlate` per test | {fmt_time(valid['correlate_s'])} | {ratio(valid['correlate_s'], five)} |"
    )
    for label, (osa, mpo) in predict.items():
        lines.append(f"| Rust predict {label}, OSA / MPO, N = 1e5 | {fmt_time(osa)} / {fmt_time(mpo)} | |")
    if avx2:
        path = ("with AVX2 (runtime-detected: this CPU has it);",
                "the portable path, used on CPUs without AVX2 (bit-identical results), is not benchmarked here.")  # fmt: skip
    elif avx2 is None:
        path = ("(AVX2 support of this CPU unknown: the AVX2 or the portable path ran, both give", "bit-identical results).")
    else:
        path = ("on the portable path (this CPU has no AVX2; the AVX2 path gives bit-identical", "results).")
    lines += [
        "",
        f"Goal at most {GOAL_CORRELATION_S * 1e3:g} ms: {goal(five <= GOAL_CORRELATION_S)} ({fmt_time(five)}) {path[0]}",
        path[1],
        "",
        "Reproduce the section alone: `cargo bench -p airmotor-sysid --bench identify` (and",
        "`--bench validate`) `-- --warm-up-time 1 --measurement-time 3`, then",
        "`.venv/bin/python benches/peers_identify.py --json target/bench/peers_identify.json`,",
        "`.venv/bin/python benches/peers_validate.py --json target/bench/peers_validate.json` and",
        "`.venv/bin/python benches/report_identify.py --peers-identify target/bench/peers_identify.json",
        "--peers-validate target/bench/peers_validate.json --criterion target/criterion --since EPOCH`",
        "(EPOCH: the session's start, `date +%s`); `bash benches/run.sh` runs it with everything else.",
        "",
    ]
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--peers-identify", type=Path, required=True, help="benches/peers_identify.py's JSON")
    parser.add_argument("--peers-validate", type=Path, required=True, help="benches/peers_validate.py's JSON")
    parser.add_argument("--criterion", type=Path, required=True)
    parser.add_argument("--since", type=float, required=True, help="session start (Unix time)")
    parser.add_argument("--criterion-load", help="the 1, 5, 15 min load averages before the criterion runs")
    parser.add_argument("--out", type=Path, default=ROOT / "BENCHMARKS.md")
    args = parser.parse_args()
    criterion_load = parse_load(args.criterion_load)
    ident = load_json(args.peers_identify, args.since)
    valid = load_json(args.peers_validate, args.since)
    new = section(args.criterion, args.since, ident, valid, criterion_load)
    write_section(args.out, new, HEADING, NEXT)


if __name__ == "__main__":
    main()
