"""Writes BENCHMARKS.md from one benchmark session: criterion's medians for
fmu/benches/do_step.rs and runner/benches/master.rs (target/criterion/**/new/estimates.json),
the JSON of benches/fmpy_prbs.py, and for the Runner section the JSON of
benches/fmpy_runner.py and benches/startup.py, with the machine they ran on. Run by
benches/run.sh; refuses results older than --since (the session's start), so every figure
comes from the same session.

Usage: ``python benches/report.py --fmpy FMPY.json --criterion DIR --since EPOCH
[--runner-fmpy FMPY_RUNNER.json --startup STARTUP.json] [--out FILE]``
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

# runner/benches/master.rs
RUNNER_CSV = "master_trivial_1e6/csv_every_step"
RUNNER_DECIMATED = "master_trivial_1e6/csv_decimated_1000"
RUNNER_AIRMOTOR = "master_airmotor/prbs_1000x10ms_csv_every_step"
RUNNER_STARTUP = {m: f"startup_open_instantiate_initialise/{m}" for m in ("Trivial", "AirMotor")}
RUNNER_STEPS = 1_000_000  # steps of the two Trivial experiments
# The runner's goals (the issue's): steps per second, start-up, and speed-up over FMPy.
GOAL_CSV_STEPS_PER_S = 5e6
GOAL_DECIMATED_STEPS_PER_S = 20e6
GOAL_STARTUP_S = 5e-3
GOAL_FMPY_RATIO = 100.0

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


def load_average() -> list[float] | None:
    """The 1, 5 and 15 min load averages."""
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:
        return None


def machine(load_start: list[float] | None) -> dict:
    """What a peer script records of the machine it ran on (load at its start and now)."""
    return {
        "machine": cpu_model(),
        "os": f"{platform.system()} {platform.release()} {platform.machine()}",
        "cpus": os.cpu_count(),
        "load_average_start": load_start,  # 1, 5 and 15 minutes
        "load_average_end": load_average(),
    }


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


def load_json(path: Path, since: float) -> dict:
    if path.stat().st_mtime < since:
        sys.exit(f"{path} predates this session: rerun benches/run.sh")
    return json.loads(path.read_text())


def goal(ok: bool) -> str:
    return "met" if ok else "**NOT met**"


def fmt_rate(per_s: float) -> str:
    return f"{per_s / 1e6:.2f} M" if per_s >= 1e6 else f"{per_s / 1e3:.0f} k"


def runner_section(criterion: Path, since: float, fmpy: dict, startup: dict, bare_air_motor: float) -> list[str]:
    """The Runner section: master cost per step, start-up, and FMPy on the same experiments."""
    csv = criterion_median(criterion, RUNNER_CSV, since)
    decimated = criterion_median(criterion, RUNNER_DECIMATED, since)
    air_motor = criterion_median(criterion, RUNNER_AIRMOTOR, since)
    library = {m: criterion_median(criterion, b, since) for m, b in RUNNER_STARTUP.items()}
    samples, decimation = fmpy["prbs_samples"], fmpy["decimation"]
    csv_step, decimated_step, air_step = csv / RUNNER_STEPS, decimated / RUNNER_STEPS, air_motor / samples
    cli = startup["commands"]
    fmpy_trivial = {k: v["median_s"] / fmpy["trivial_steps"] for k, v in fmpy["trivial"].items()}
    fmpy_air = {k: v["median_s"] / samples for k, v in fmpy["airmotor"].items()}
    fmpy_start = {k: v["median_s"] for k, v in fmpy["startup"].items()}
    csv_rate, decimated_rate = 1 / csv_step, 1 / decimated_step

    lines = [
        "",
        "## Runner (`airmotor`): master cost per step and start-up",
        "",
        "The co-simulation master of `runner/` (what `airmotor run` and `airmotor simulate` execute)",
        "through its library API, in-process, on imported `.fmu` archives (criterion,",
        "`runner/benches/master.rs`): instantiation (`FmuUnit::new`), `Plan::new`, `Plan::run`",
        "(initialisation; per step: the input's signal evaluated and set, `fmi2DoStep`, the outputs",
        "read, a CSV row formatted and written through a 64 KiB buffer when one is due;",
        "termination) and the instance freed. Creating the CSV file and its final flush, fsync and",
        "rename happen once per file and are left out. Trivial is the C test FMU",
        "`tests/c_fmus/Trivial` (FMI 2.0, `y = u`, nothing else), so its figures are the runner's own",
        "cost: `u` driven by `n % 1000` at step n, `y` recorded. AirMotor is the FMI 2 FMU on the PRBS",
        "above, its six Float64 outputs recorded every step.",
        "",
        "| experiment | median | per step | steps/s | goal |",
        "|---|---:|---:|---:|---|",
        f"| Trivial, {RUNNER_STEPS:,} steps of 1 ms, a CSV row every step | {fmt_time(csv)} | {fmt_time(csv_step)}"
        f" | {fmt_rate(csv_rate)} | >= {fmt_rate(GOAL_CSV_STEPS_PER_S)}: {goal(csv_rate >= GOAL_CSV_STEPS_PER_S)} |",
        f"| Trivial, {RUNNER_STEPS:,} steps of 1 ms, every {decimation}th point recorded | {fmt_time(decimated)}"
        f" | {fmt_time(decimated_step)} | {fmt_rate(decimated_rate)}"
        f" | >= {fmt_rate(GOAL_DECIMATED_STEPS_PER_S)}: {goal(decimated_rate >= GOAL_DECIMATED_STEPS_PER_S)} |",
        f"| AirMotor, {samples}-sample PRBS at 10 ms, a CSV row every step | {fmt_time(air_motor)}"
        f" | {fmt_time(air_step)} | {fmt_rate(1 / air_step)} | - |",
        "",
        f"On AirMotor the master adds {fmt_time(max(air_motor - bare_air_motor, 0.0) / samples)} per step to the bare",
        f"FMI loop of the first table ({fmt_time(bare_air_motor)} for the same experiment: one output read,",
        "nothing recorded, no archive).",
        "",
        f"| start-up (goal < {GOAL_STARTUP_S * 1e3:g} ms) | Trivial | AirMotor |",
        "|---|---:|---:|",
    ]

    def startup_cell(seconds: float) -> str:
        return f"{fmt_time(seconds)}, {goal(seconds < GOAL_STARTUP_S)}"

    for label, trivial, air in [
        (
            "library: `Fmu::open` (unzip, parse, load) + instantiate + initialise + terminate + free",
            library["Trivial"],
            library["AirMotor"],
        ),
        (
            "process: `airmotor run` on a one-step scenario (writes results.csv, summary.json)",
            cli["airmotor_run/Trivial"]["median_s"],
            cli["airmotor_run/AirMotor"]["median_s"],
        ),
        (
            "process: `airmotor simulate FMU --stop-time H --step-size H`",
            cli["airmotor_simulate/Trivial"]["median_s"],
            cli["airmotor_simulate/AirMotor"]["median_s"],
        ),
    ]:
        lines.append(f"| {label} | {startup_cell(trivial)} | {startup_cell(air)} |")
    lines += [
        "",
        "AirMotor's archive holds a 1 MB shared library, deflated: inflating it is most of its",
        f"start-up. Processes timed with {startup['tool']} (`benches/startup.py`, release build, median",
        f"of {next(iter(cli.values()))['runs']} runs after {startup['warmup']} warm-up runs).",
        "",
        "### Runner against FMPy",
        "",
        f"FMPy on the same experiments (`benches/fmpy_runner.py`; Trivial over {fmpy['trivial_steps']:,} steps, costs",
        "per step compared). FMPy's co-simulation communication step is its output interval, so its",
        f"decimated figure is a hand-written `FMU2Slave` loop keeping every {decimation}th value.",
        "",
        f"| experiment | runner | FMPy | FMPy / runner | goal >= {GOAL_FMPY_RATIO:g}x |",
        "|---|---:|---|---:|---|",
    ]
    # The 100x goal is about the runner's own cost: the Trivial FMU does no work of its own.
    # On AirMotor the FMU's physics (the bare FMI loop above) bounds any ratio, and start-up
    # has its own goal (< 5 ms, above).
    air_bound = "- (bounded by the FMU's own physics)"
    startup_note = "- (goal: < 5 ms, above)"
    rows = [
        ("Trivial, per step, CSV every step", csv_step, "`simulate_fmu` + `write_csv` (the same job)",
         fmpy_trivial["simulate_fmu_write_csv"], None),
        ("Trivial, per step, CSV every step", csv_step, "`simulate_fmu`, result in memory (no CSV written)",
         fmpy_trivial["simulate_fmu"], None),
        ("Trivial, per step, decimated", decimated_step, "`FMU2Slave` loop", fmpy_trivial["fmu2slave_loop_decimated_1000"], None),
        ("AirMotor PRBS, per step, CSV every step", air_step, "`simulate_fmu`, every output", fmpy_air["simulate_fmu"],
         air_bound),
        ("AirMotor PRBS, per step, CSV every step", air_step, "`simulate_fmu` + `write_csv`", fmpy_air["simulate_fmu_write_csv"],
         air_bound),
        ("start-up in-process, Trivial", library["Trivial"], "extract, read, instantiate, initialise, free",
         fmpy_start["open_instantiate_initialise/Trivial"], startup_note),
        ("start-up in-process, AirMotor", library["AirMotor"], "extract, read, instantiate, initialise, free",
         fmpy_start["open_instantiate_initialise/AirMotor"], startup_note),
        ("start-up process, one step, Trivial", cli["airmotor_simulate/Trivial"]["median_s"], "`fmpy simulate`",
         cli["fmpy_simulate/Trivial"]["median_s"], startup_note),
        ("start-up process, one step, AirMotor", cli["airmotor_simulate/AirMotor"]["median_s"], "`fmpy simulate`",
         cli["fmpy_simulate/AirMotor"]["median_s"], startup_note),
    ]  # fmt: skip
    for label, ours, how, theirs, note in rows:
        ratio = theirs / ours
        verdict = note if note else goal(ratio >= GOAL_FMPY_RATIO)
        lines.append(
            f"| {label} | {fmt_time(ours)} | {how}: {fmt_time(theirs)} | {ratio:,.1f}x | {verdict} |"
        )
    lines += [
        "",
        f"FMPy {fmpy['fmpy']}, Python {fmpy['python']}: medians of {fmpy['trivial']['simulate_fmu']['runs']} runs"
        f" (Trivial) and {fmpy['airmotor']['simulate_fmu']['runs']} runs (AirMotor, in-process start-up) after"
        " one warm-up run.",
    ]
    return lines


def fmt_time(seconds: float) -> str:
    if seconds < 1e-6:
        return f"{seconds * 1e9:.1f} ns"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} us"
    return f"{seconds * 1e3:.3f} ms"


def fmt_load(load: list[float] | None) -> str:
    """A load average triple as `1.00 / 0.90 / 0.80` (or `unknown`)."""
    return "unknown" if not load else " / ".join(f"{v:.2f}" for v in load)


def load_note(peak: float, limit: float) -> list[str]:
    """The warning a section carries when the load average went above `limit`."""
    if peak <= limit:
        return []
    return [
        f"- **note**: the load average reached {peak:.2f} (above {limit:g}): other work shared the two",
        "  cores during this session (each benchmark was run once), so these figures are noisier, and",
        "  likely slower, than on an idle machine.",
    ]


def splice(text: str, new: list[str], heading: str, before: str | None = None) -> str:
    """`text` with the section under `heading` (a line equal to it or starting with it and a
    space) replaced by `new`, up to the next `## ` heading; else `new` inserted before the
    section `before`, else appended. The rest of the text is kept byte for byte."""

    def at(name: str) -> int | None:
        return next((i for i, line in enumerate(lines) if line == name or line.startswith(name + " ")), None)

    lines = text.split("\n")
    start = at(heading)
    if start is None:
        start = at(before) if before else None
        if start is None:
            while lines and lines[-1] == "":
                lines.pop()
            return "\n".join(lines + new)
        end = start
    else:
        end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")), len(lines))
    while start > 0 and lines[start - 1] == "":  # `new` brings its own blank line before
        start -= 1
    tail = lines[end:]
    if tail:  # and its own blank line after
        while tail and tail[0] == "":
            tail.pop(0)
        if new and new[-1] != "":
            new = new + [""]
    return "\n".join(lines[:start] + new + tail)


def session_loads(loads: dict[str, list[float] | None]) -> tuple[dict[str, list[float] | None], float]:
    """The load averages a section names, with the report's own added, and their peak (the
    largest 1 or 5 min average)."""
    loads = dict(loads)
    try:
        loads["report"] = [round(v, 2) for v in os.getloadavg()]
    except OSError:
        pass
    return loads, max((max(load[:2]) for load in loads.values() if load), default=0.0)


def code_version(*paths: str) -> str:
    """The commit, and whether `paths` have uncommitted changes."""
    dirty = command("git", "status", "--porcelain", "--", *paths)
    return command("git", "rev-parse", "--short", "HEAD") + (
        " + uncommitted changes" if dirty not in ("", "unknown") else ""
    )


def parse_load(text: str | None) -> list[float] | None:
    """`--criterion-load`'s text (as /proc/loadavg writes it) as the 1, 5, 15 min averages."""
    return [float(v) for v in text.split()[:3]] if text else None


def write_section(out: Path, new: list[str], heading: str, before: str | None = None) -> None:
    """Replaces (or adds) one section of `out`, leaving the rest as it was."""
    old = out.read_text() if out.is_file() else ""
    out.write_text(splice(old, new, heading, before))
    print(f"wrote {heading[3:]} in {out}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmpy", type=Path, required=True)
    parser.add_argument("--criterion", type=Path, required=True)
    parser.add_argument("--since", type=float, required=True, help="session start (Unix time)")
    parser.add_argument("--runner-fmpy", type=Path, help="benches/fmpy_runner.py's JSON (Runner section)")
    parser.add_argument("--startup", type=Path, help="benches/startup.py's JSON (Runner section)")
    parser.add_argument("--out", type=Path, default=ROOT / "BENCHMARKS.md")
    args = parser.parse_args()

    fmpy = load_json(args.fmpy, args.since)
    if (args.runner_fmpy is None) != (args.startup is None):
        sys.exit("--runner-fmpy and --startup go together")
    samples, h = fmpy["samples"], fmpy["step_s"]
    simulated = samples * h

    one_step = criterion_median(args.criterion, DO_STEP, args.since)
    rust = {m: criterion_median(args.criterion, b, args.since) for m, b in PRBS.items()}

    dirty = command("git", "status", "--porcelain", "--", "fmu", "modelDescription", "runner", "tests/c_fmus")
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
    ]
    if args.runner_fmpy is not None:
        runner = load_json(args.runner_fmpy, args.since)
        startup = load_json(args.startup, args.since)
        lines += runner_section(args.criterion, args.since, runner, startup, rust["AirMotor"])
    lines += [
        "",
        "Reproduce: `bash benches/run.sh` (needs `.venv` from `scripts/test.sh`, and hyperfine for",
        "the process start-up figures if installed; about 4 minutes on 2 cores).",
        "",
    ]
    args.out.write_text("\n".join(lines))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
