"""Writes the ``## Model exchange`` section of BENCHMARKS.md: criterion's medians of
runner/benches/me.rs (the runner's solvers on the C test FMUs BouncingBall and VanDerPol,
FMI 3, over their default experiments, end to end through ``simulate``), the solver work the
benchmark printed (``ME-WORK`` lines of its log: steps, evaluations, events), divided into a
cost per step and per event, next to FMPy's CVode and Euler from benches/peers_me.py, with the
machine and the commit. Replaces the section in place (or appends it); refuses results older
than --since.

Usage: ``python benches/report_me.py --log BENCH.log --peers PEERS_ME.json --criterion DIR
--since EPOCH [--out FILE]``
"""

from __future__ import annotations

import argparse
import datetime as dt
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from report import ROOT, command, cpu_model, criterion_median, fmt_load, fmt_time, load_average, load_json, write_section  # noqa: E402

HEADING = "## Model exchange"
EXPERIMENTS = {
    "me_bouncing_ball": "BouncingBall (3 s, outputs every 10 ms)",
    "me_van_der_pol": "VanDerPol (20 s, outputs every 100 ms)",
}
SOLVERS = {"dopri5": "Dormand-Prince 5(4), rtol 1e-6", "bdf2": "BDF2, rtol 1e-6", "euler_1e-3": "Euler, h = 1 ms"}


def work(log: Path) -> dict[str, dict[str, int]]:
    found = {}
    for line in log.read_text().splitlines():
        m = re.match(r"ME-WORK (\S+) (.*)", line)
        if m:
            found[m.group(1)] = {k: int(v) for k, v in (kv.split("=") for kv in m.group(2).split())}
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--log", type=Path, required=True)
    parser.add_argument("--peers", type=Path, required=True)
    parser.add_argument("--criterion", type=Path, required=True)
    parser.add_argument("--since", type=float, required=True)
    parser.add_argument("--out", type=Path, default=ROOT / "BENCHMARKS.md")
    args = parser.parse_args()
    peers = load_json(args.peers, args.since)
    counts = work(args.log)
    lines = [
        HEADING,
        "",
        "The runner's model exchange (`runner/src/me.rs`, `runner/src/solver/`) on the C test FMUs",
        "`tests/c_fmus/BouncingBall` (state events: the bounces, located on the dense output) and",
        "`tests/c_fmus/VanDerPol`, FMI 3, over their default experiments, end to end through",
        "`simulate` (open the archive, instantiate, integrate, write the CSV): criterion medians of",
        "`runner/benches/me.rs`. Per step and per event divide the whole run by the solver's accepted",
        "steps and by the events it handled. FMPy 0.3.32 runs the same FMUs with CVode (rtol 1e-6)",
        "and Euler (h = 1 ms) and `write_csv` (`benches/peers_me.py`); fmusim is not installed here.",
        "",
        f"- date: {dt.datetime.now(dt.timezone.utc):%Y-%m-%d %H:%M} UTC; code: {command('git', 'rev-parse', '--short', 'HEAD')}",
        f"- CPU: {cpu_model()}, 2 cores (shared machine); load average {fmt_load(load_average())}",
        f"- FMPy {peers['fmpy']}, Python {peers['python']}: median of {peers['runs']} runs after one warm-up",
        "",
        "| experiment | solver | runner | steps | events | per step | per event | FMPy | FMPy / runner |",
        "|---|---|---:|---:|---:|---:|---:|---|---:|",
    ]
    for group, label in EXPERIMENTS.items():
        for solver, name in SOLVERS.items():
            key = f"{group}/{solver}"
            t = criterion_median(args.criterion, key, args.since)
            w = counts.get(key, {})
            steps, events = w.get("steps", 0), w.get("events", 0)
            peer_key = f"{group}/cvode" if solver != "euler_1e-3" else f"{group}/euler_1e-3"
            peer_name = "CVode" if solver != "euler_1e-3" else "Euler"
            peer = peers["results"].get(peer_key)
            lines.append(
                f"| {label} | {name} | {fmt_time(t)} | {steps} | {events} | "
                f"{fmt_time(t / steps) if steps else '-'} | {fmt_time(t / events) if events else '-'} | "
                f"{peer_name}: {fmt_time(peer) if peer else '-'} | {peer / t:.1f}x |"
            )
    lines += [
        "",
        "Reproduce: `cargo bench -p airmotor-runner --bench me -- --warm-up-time 1 --measurement-time 3 | tee me.log`,",
        "`.venv/bin/python benches/peers_me.py --json me.json`, then",
        "`.venv/bin/python benches/report_me.py --log me.log --peers me.json --criterion target/criterion --since 0`.",
        "",
    ]
    write_section(args.out, lines, HEADING)


if __name__ == "__main__":
    main()
