"""Writes BENCHMARKS.md from one benchmark session: criterion's medians for
fmu/benches/do_step.rs (target/criterion/**/new/estimates.json) and the JSON of
benches/fmpy_prbs.py, with the machine they ran on. Run by benches/run.sh; refuses criterion
results older than --since (the session's start), so both sides come from the same session.

Usage: ``python benches/report.py --fmpy FMPY.json --criterion DIR --since EPOCH [--out FILE]``
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GOAL = 10_000  # real-time factor the project asks for

# criterion benchmark id -> folder under target/criterion
DO_STEP = "fmi2DoStep/AirMotor/10ms"
PRBS = {"AirMotor": "prbs_1000x10ms/AirMotor", "AirMotorServo": "prbs_1000x10ms/AirMotorServo"}

FMPY_LABELS = {
    "simulate_fmu": "`fmpy.simulate_fmu(<.fmu>, input=...)`, whole call",
    "simulate_fmu_preloaded": "`simulate_fmu` on the extracted FMU, model description given",
    "fmu2slave_loop": "hand-written `FMU2Slave` loop (setReal, doStep, getReal)",
}


def command(*args: str) -> str:
    try:
        return subprocess.run(args, capture_output=True, text=True, check=True, cwd=ROOT).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def criterion_median(directory: Path, bench_id: str, since: float) -> float:
    """Median point estimate in seconds."""
    # criterion stores group/function as nested folders, and flattens the slashes of a
    # benchmark_function id ("a/b/c" -> "a_b_c")
    for base in (directory / bench_id, directory / bench_id.replace("/", "_")):
        path = base / "new" / "estimates.json"
        if path.is_file():
            if path.stat().st_mtime < since:
                sys.exit(f"{path} predates this session: rerun benches/run.sh")
            return json.loads(path.read_text())["median"]["point_estimate"] * 1e-9
    sys.exit(f"no criterion estimates for {bench_id} under {directory}")


def fmt_time(seconds: float) -> str:
    if seconds < 1e-6:
        return f"{seconds * 1e9:.1f} ns"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} us"
    return f"{seconds * 1e3:.3f} ms"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmpy", type=Path, required=True)
    parser.add_argument("--criterion", type=Path, required=True)
    parser.add_argument("--since", type=float, required=True, help="session start (Unix time)")
    parser.add_argument("--out", type=Path, default=ROOT / "BENCHMARKS.md")
    args = parser.parse_args()

    fmpy = json.loads(args.fmpy.read_text())
    if args.fmpy.stat().st_mtime < args.since:
        sys.exit(f"{args.fmpy} predates this session: rerun benches/run.sh")
    samples, h = fmpy["samples"], fmpy["step_s"]
    simulated = samples * h

    one_step = criterion_median(args.criterion, DO_STEP, args.since)
    rust = {m: criterion_median(args.criterion, b, args.since) for m, b in PRBS.items()}

    dirty = command("git", "status", "--porcelain", "--", "fmu", "modelDescription")
    commit = command("git", "rev-parse", "--short", "HEAD") + (" + uncommitted changes" if dirty not in ("", "unknown") else "")
    lines = [
        "<!-- BENCHMARKS.md: written by benches/run.sh (benches/report.py) from one benchmark session;",
        "     do not edit the figures by hand, rerun `bash benches/run.sh`. -->",
        "# Benchmarks",
        "",
        f"The same {samples}-sample PRBS experiment at a {h * 1e3:g} ms communication step",
        f"({simulated:g} s of simulated time) run through the FMI 2.0 co-simulation API, in-process",
        "from Rust (criterion, `fmu/benches/do_step.rs`) and from Python through FMPy",
        "(`benches/fmpy_prbs.py`, packaged FMI 2 FMUs), measured in the same session.",
        "AirMotor: `valve_command` 900 / 1050 counts; AirMotorServo: `setpoint` 400 / 500 rev/min;",
        "both from the same 16-bit maximum-length LFSR, `speed` read after every step.",
        "A Rust experiment covers fmi2Instantiate, initialisation, 1000 x (fmi2SetReal, fmi2DoStep,",
        "fmi2GetReal), fmi2Terminate and fmi2FreeInstance.",
        "",
        "## Machine and session",
        "",
        f"- date: {dt.datetime.now(dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}",
        f"- CPU: {cpu_model()}, nproc = {os.cpu_count()} (shared machine)",
        f"- OS: {platform.system()} {platform.release()} {platform.machine()}",
        f"- rustc: {command('rustc', '--version')}",
        f"- Python {fmpy['python']}, FMPy {fmpy['fmpy']}, numpy {fmpy['numpy']}",
        f"- code: {commit}",
        "- criterion: `--warm-up-time 1 --measurement-time 3`, median of the samples;",
        f"  FMPy: median of {next(iter(fmpy['models'].values()))['simulate_fmu']['runs']} runs after one warm-up run",
        "",
        "## Rust, in-process FMI 2 calls (criterion medians)",
        "",
        "| benchmark | median | per 10 ms step | real-time factor |",
        "|---|---:|---:|---:|",
        f"| one `fmi2DoStep` of 10 ms, AirMotor (1 ms internal step) | {fmt_time(one_step)} | {fmt_time(one_step)} | {h / one_step:,.0f}x |",
    ]
    for model, t in rust.items():
        lines.append(
            f"| {samples}-sample PRBS experiment, {model} | {fmt_time(t)} | {fmt_time(t / samples)} | {simulated / t:,.0f}x |"
        )
    lines += [
        "",
        "## FMPy, same experiments (medians)",
        "",
        "| model | driven by | median | per step | real-time factor | FMPy / Rust |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for model, figures in fmpy["models"].items():
        for label, f in figures.items():
            t = f["median_s"]
            lines.append(
                f"| {model} | {FMPY_LABELS.get(label, label)} | {fmt_time(t)} | {fmt_time(t / samples)} |"
                f" {simulated / t:,.0f}x | {t / rust[model]:,.1f}x |"
            )
    worst = min(simulated / t for t in rust.values())
    verdict = "met" if worst >= GOAL else "NOT met"
    lines += [
        "",
        "## Real-time factor",
        "",
        f"Real-time factor = {simulated:g} s simulated / wall time of the whole experiment.",
        f"Goal: at least {GOAL:,}x faster than real time through the FMI API: **{verdict}**",
        f"(slowest Rust experiment: {worst:,.0f}x).",
        "FMPy's figures include the Python interpreter in the loop (ctypes calls, input",
        "interpolation and recording), which is what the ratios measure; `simulate_fmu` adds",
        "unzipping, XML parsing and library loading per call.",
        "",
        "Reproduce: `bash benches/run.sh` (needs `.venv` from `scripts/test.sh`; about 2 minutes).",
        "",
    ]
    args.out.write_text("\n".join(lines))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
