"""Writes the ``## Control design`` section of BENCHMARKS.md from one benchmark session:
criterion's medians for design/benches/design.rs (target/criterion/**/new/estimates.json) next
to the JSON of benches/peers_design.py (numpy and python-control on the same designs), with the
machine they ran on. Run by benches/run.sh; refuses results older than --since (the session's
start), so every figure comes from the same session.

The section is replaced in place if BENCHMARKS.md already has it, else appended at the end;
the rest of the file is left untouched, so this part can be rerun on its own.

Usage: ``python benches/report_design.py --peers PEERS_DESIGN.json --criterion DIR --since EPOCH
[--criterion-load "L1 L5 L15"] [--out FILE]``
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
    code_version,
    command,
    cpu_model,
    criterion_median,
    fmt_load,
    fmt_time,
    goal,
    load_json,
    load_note,
    parse_load,
    session_loads,
    write_section,
)

HEADING = "## Control design"
GOAL_S = 1e-3  # one design (Sylvester solve + margins on 2048 frequencies), "well under 1 ms"
MODELS = {
    "arx221": "medium ARX(2,2,1), 10 ms",
    "arx332_nk2": "ARX(3,3) with nk = 2, 50 ms",
}
JOBS = {
    "sylvester": ("Sylvester solve (pole placement, T = S(1))", "numpy: Sylvester matrix, SVD rank check, `lstsq`"),
    "margins_2048": (
        "robustness on 2048 frequencies, refined (`analyse`)",
        "python-control: L on 2048 frequencies + `stability_margins(method=\"poly\")`",
    ),
    "design_and_margins_2048": ("both: one design", "both: numpy solve + python-control margins"),
}
LOAD_NOTE = 1.5


def ratio(peer: float, rust: float) -> str:
    r = peer / rust
    return f"{r:,.0f}x" if r >= 100 else f"{r:.1f}x"


def section(criterion: Path, since: float, peers: dict, criterion_load: list[float] | None) -> list[str]:
    meta, res = peers["meta"], peers["results"]

    def rust(key: str) -> float:
        # The peers' key `design/<model>/<job>` is criterion's group `design/<model>`, whose
        # folder is `design_<model>`, and function `<job>`.
        group, job = key.rsplit("/", 1)
        return criterion_median(criterion, f"{group.replace('/', '_')}/{job}", since)

    def peer(key: str) -> float:
        if key not in res:
            sys.exit(f"{key} missing from peers_design.py's JSON: rerun benches/peers_design.py")
        return res[key]

    loads, peak = session_loads(
        {
            "before the criterion run": criterion_load,
            "before the peers": meta.get("load_average_start"),
            "after them": meta.get("load_average_end"),
        }
    )
    commit = code_version("design", "benches")
    lines = [
        "",
        HEADING,
        "",
        "One pole-assignment design of `design/` (the `airmotor-design` crate) through its library",
        "API (criterion, `design/benches/design.rs`, `--warm-up-time 1 --measurement-time 3`, median",
        "of the samples) next to numpy and python-control doing the same work",
        "(`benches/peers_design.py`, median of repeated runs after one warm-up run), in the same",
        "session: targets wn = 4 rad/s, zeta = 0.9, two auxiliary poles at 0.8. The Rust robustness",
        "figures are closed-loop poles, modulus margin and the peaks of Syp, Sup and Typ on 2048",
        "frequencies refined between grid points, and the gain, phase and delay margins at refined",
        "crossings; the peer's are the same figures from python-control's frequency response on",
        "2048 frequencies and its polynomial-root margins. Ratio = peer median / Rust median.",
        "Timings are not tests: these are figures of one run on a shared machine.",
        "",
        "### Machine and session",
        "",
        f"- date: {dt.datetime.now(dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}",
        f"- CPU: {meta.get('machine') or cpu_model()}, {meta.get('cpus', os.cpu_count())} cores (shared machine)",
        f"- OS: {meta.get('os', 'unknown')}; rustc: {command('rustc', '--version')}",
        "- load average (1 / 5 / 15 min): " + "; ".join(f"{w}: {fmt_load(l)}" for w, l in loads.items()),
        f"- Python {meta['python']}, numpy {meta['numpy']}, python-control {meta['control']};"
        f" {meta['repeats']} repeats",
        f"- code: {commit}",
        *load_note(peak, LOAD_NOTE),
        "",
        "### One design",
        "",
        "| model | job | Rust | peer | peer job | ratio |",
        "|---|---|---:|---:|---|---:|",
    ]
    slowest = 0.0
    for model, label in MODELS.items():
        for job, (rust_job, peer_job) in JOBS.items():
            key = f"design/{model}/{job}"
            r, p = rust(key), peer(key)
            if job == "design_and_margins_2048":
                slowest = max(slowest, r)
            lines.append(f"| {label} | {rust_job} | {fmt_time(r)} | {fmt_time(p)} | {peer_job} | {ratio(p, r)} |")
    lines += [
        "",
        f"Goal: one design (Sylvester solve and margins on 2048 frequencies) well under 1 ms:"
        f" {goal(slowest < GOAL_S)} (slowest: {fmt_time(slowest)}). python-control's polynomial",
        "margins alone (`stability_margins(method=\"poly\")`): "
        + ", ".join(f"{fmt_time(peer(f'design/{m}/margins_poly'))} ({MODELS[m]})" for m in MODELS)
        + ".",
        "",
        "Reproduce the section alone: `cargo bench -p airmotor-design --bench design -- --warm-up-time 1",
        "--measurement-time 3`, then `.venv/bin/python benches/peers_design.py --json",
        "target/bench/peers_design.json` and `.venv/bin/python benches/report_design.py --peers",
        "target/bench/peers_design.json --criterion target/criterion --since EPOCH` (EPOCH: the",
        "session's start, `date +%s`); `bash benches/run.sh` runs it with everything else.",
        "",
    ]
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--peers", type=Path, required=True, help="benches/peers_design.py's JSON")
    parser.add_argument("--criterion", type=Path, required=True)
    parser.add_argument("--since", type=float, required=True, help="session start (Unix time)")
    parser.add_argument("--criterion-load", help="the 1, 5, 15 min load averages before the criterion run")
    parser.add_argument("--out", type=Path, default=ROOT / "BENCHMARKS.md")
    args = parser.parse_args()
    peers = load_json(args.peers, args.since)
    write_section(args.out, section(args.criterion, args.since, peers, parse_load(args.criterion_load)), HEADING)


if __name__ == "__main__":
    main()
