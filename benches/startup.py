"""Start-up of the command lines: a whole process that imports an FMU and takes one
communication step, `airmotor` (the runner, release build) against `fmpy` (FMPy's command
line), on the Trivial C FMU and on the FMI 2 AirMotor.

- ``airmotor run <one-step scenario>``: the scenario file read and checked, the FMU unzipped,
  parsed and loaded, one step, results.csv and summary.json written;
- ``airmotor simulate <fmu> --stop-time H --step-size H``: the same without a scenario file;
- ``fmpy simulate <fmu> --stop-time H --output-interval H --output-file ...``.

Timed with hyperfine (``--shell=none``, 3 warm-up runs) when it is on PATH, else with a loop
of ``subprocess.run`` here (same warm-up); the median wall time of each command is reported,
with the tool used. Usage: ``.venv/bin/python benches/startup.py [--runs N] [--json OUT]``;
the binary is ``$AIRMOTOR_BIN`` or ``target/release/airmotor``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fmpy_runner import air_motor_fmu, target_dir, trivial_fmu  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
WARMUP = 3

SCENARIO = """\
description = "start-up benchmark: one communication step of {model}"

[experiment]
stop = {h}
step = {h}

[[unit]]
name = "unit"
fmu = "{fmu}"

[[stimulus]]
input = "unit.{input}"
kind = "constant"
value = {value}
"""


def airmotor_binary() -> Path:
    path = Path(os.environ.get("AIRMOTOR_BIN", target_dir() / "release" / "airmotor"))
    if not path.is_file():
        sys.exit(f"{path} does not exist: run `cargo build --release -p airmotor-runner` first")
    return path


def fmpy_command() -> list[str]:
    """FMPy's command line (the `fmpy` entry point beside the Python running this script)."""
    script = Path(sys.executable).parent / "fmpy"
    if not script.is_file():
        sys.exit(f"{script} does not exist: run this with the Python of .venv (scripts/test.sh makes it)")
    return [str(script)]


def commands(work: Path) -> dict[str, list[str]]:
    airmotor = str(airmotor_binary())
    result = {}
    for model, fmu, h, name, value in [
        ("Trivial", trivial_fmu(), 0.001, "u", 1.0),
        ("AirMotor", air_motor_fmu(), 0.01, "valve_command", 1000.0),
    ]:
        scenario = work / f"{model}.toml"
        scenario.write_text(SCENARIO.format(model=model, fmu=fmu.as_posix(), h=h, input=name, value=value))
        out = work / model
        result[f"airmotor_run/{model}"] = [airmotor, "run", str(scenario), "--out", str(out / "run")]
        result[f"airmotor_simulate/{model}"] = [
            airmotor, "simulate", str(fmu), "--stop-time", str(h), "--step-size", str(h),
            "--output-file", str(out / "simulate.csv"),
        ]  # fmt: skip
        result[f"fmpy_simulate/{model}"] = [
            *fmpy_command(), "simulate", str(fmu), "--stop-time", str(h), "--output-interval", str(h),
            "--output-file", str(out / "fmpy.csv"),
        ]  # fmt: skip
    return result


def check(name: str, command: list[str]) -> None:
    proc = subprocess.run(command, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"{name}: `{' '.join(command)}` exited with {proc.returncode}:\n{proc.stdout}{proc.stderr}")


def with_hyperfine(hyperfine: str, cmds: dict[str, list[str]], runs: int, work: Path) -> dict:
    export = work / "hyperfine.json"
    args = [hyperfine, "--shell=none", "--warmup", str(WARMUP), "--runs", str(runs), "--export-json", str(export)]
    for name, command in cmds.items():
        args += ["--command-name", name, subprocess.list2cmdline(command)]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    results = {}
    for entry in json.loads(export.read_text())["results"]:
        results[entry["command"]] = {
            "median_s": entry["median"],
            "min_s": entry["min"],
            "mean_s": entry["mean"],
            "runs": len(entry["times"]),
        }
    return results


def with_loop(cmds: dict[str, list[str]], runs: int) -> dict:
    results = {}
    for name, command in cmds.items():
        times = []
        for k in range(WARMUP + runs):
            t0 = time.perf_counter()
            subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            if k >= WARMUP:
                times.append(time.perf_counter() - t0)
        results[name] = {
            "median_s": statistics.median(times),
            "min_s": min(times),
            "mean_s": statistics.fmean(times),
            "runs": runs,
        }
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=30, help="timed runs per command (median reported)")
    parser.add_argument("--json", type=Path, help="also write the figures as JSON")
    parser.add_argument("--no-hyperfine", action="store_true", help="time with the subprocess loop")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="startup_"))
    try:
        cmds = commands(work)
        for name, command in cmds.items():
            check(name, command)  # each runs cleanly before it is timed
        hyperfine = None if args.no_hyperfine else shutil.which("hyperfine")
        if hyperfine:
            version = subprocess.run([hyperfine, "--version"], capture_output=True, text=True).stdout.strip()
            results = with_hyperfine(hyperfine, cmds, args.runs, work)
        else:
            version = "subprocess.run loop"
            results = with_loop(cmds, args.runs)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    report = {"tool": version, "warmup": WARMUP, "commands": results}
    print(f"start-up, median of {args.runs} runs ({version}):")
    for name, f in results.items():
        print(f"  {name:<28} {f['median_s'] * 1e3:9.3f} ms")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=2) + "\n")


if __name__ == "__main__":
    main()
