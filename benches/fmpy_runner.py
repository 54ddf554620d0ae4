"""FMPy side of the runner benchmarks: the experiments of runner/benches/master.rs through
FMPy, to compare the cost per step and the in-process start-up.

- ``trivial``: the Trivial C FMU (FMI 2.0, ``y = u``, no work of its own), 1 ms steps, ``u``
  driven by ``n % 1000`` at step n (the Rust benchmark's signal), 1e5 steps (the Rust side
  takes 1e6; per-step costs are compared):
  - ``simulate_fmu``: ``fmpy.simulate_fmu(<.fmu>, input=..., output=['y'])``, every step
    recorded (in memory; FMPy's co-simulation communication step is its output interval);
  - ``simulate_fmu_write_csv``: the same, then ``fmpy.util.write_csv`` (CSV every step, as
    the runner writes it);
  - ``fmu2slave_loop_decimated_1000``: a hand-written loop on ``FMU2Slave`` (setReal,
    doStep, getReal every step, every 1000th value kept): FMPy's nearest to decimated output.
- ``airmotor``: the FMI 2 AirMotor, the 1000-sample PRBS at 10 ms of benches/fmpy_prbs.py
  (same LFSR), every output recorded: ``simulate_fmu`` and ``simulate_fmu`` + ``write_csv``.
- ``startup``: per FMU (Trivial, AirMotor), ``extract`` + ``read_model_description`` +
  ``FMU2Slave`` instantiate, setupExperiment, enter / exit initialisation, terminate,
  freeInstance (library unloaded) and the extraction folder removed - the same work as the
  Rust ``startup_open_instantiate_initialise`` - and a one-step ``simulate_fmu`` call.

Each figure is the median of several timed runs after one warm-up run. The Trivial results
are checked (y at t + h is the u set at t) so that FMPy is known to run the experiment.
Usage: ``.venv/bin/python benches/fmpy_runner.py [--runs N] [--json OUT]`` after
``cargo xtask fmu`` and a build of the Trivial FMU (``cargo bench -p airmotor-runner``, or
``cargo test --workspace --all-targets``).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import fmpy
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.util import write_csv

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fmpy_prbs import H as PRBS_H, SAMPLES as PRBS_SAMPLES, prbs_input  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TRIVIAL_STEPS = 100_000
TRIVIAL_H = 0.001
DECIMATION = 1000


def target_dir() -> Path:
    target = os.environ.get("CARGO_TARGET_DIR")
    return ROOT / target if target else ROOT / "target"


def trivial_fmu() -> Path:
    """The Trivial.fmu that fmu_host::fixtures::c_fmu packaged: the newest of the release
    profile (the one `cargo bench` uses), else the newest of any profile."""
    pattern = "build/airmotor-tests-*/out/fixtures/valid/Trivial.fmu"
    found = []
    for profiles in ("release", "*"):
        found = sorted(target_dir().glob(f"{profiles}/{pattern}"), key=lambda p: p.stat().st_mtime, reverse=True)
        if found:
            break
    if not found:
        sys.exit("no Trivial.fmu under target/*/build/airmotor-tests-*/: run `cargo bench -p airmotor-runner` first")
    return found[0]


def air_motor_fmu() -> Path:
    path = target_dir() / "fmu" / "fmi2" / "AirMotor.fmu"
    if not path.is_file():
        sys.exit(f"{path} does not exist: run `cargo xtask fmu` first")
    return path


def timed(fn, runs: int) -> tuple[dict, object]:
    fn()  # warm-up (page cache, imports, first dlopen)
    times, result = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return {"median_s": statistics.median(times), "min_s": min(times), "runs": runs}, result


def trivial_signal(steps: int) -> np.ndarray:
    signals = np.zeros(steps + 1, dtype=[("time", np.float64), ("u", np.float64)])
    signals["time"] = np.arange(steps + 1) * TRIVIAL_H
    signals["u"] = np.arange(steps + 1) % 1000
    return signals


def bench_trivial(runs: int) -> dict:
    path = trivial_fmu()
    signals = trivial_signal(TRIVIAL_STEPS)
    stop = TRIVIAL_STEPS * TRIVIAL_H
    out_dir = Path(tempfile.mkdtemp(prefix="fmpy_runner_"))
    results = {}

    def via_simulate_fmu():
        return fmpy.simulate_fmu(
            str(path), start_time=0.0, stop_time=stop, output_interval=TRIVIAL_H, input=signals, output=["y"]
        )

    def via_simulate_fmu_write_csv():
        result = via_simulate_fmu()
        write_csv(str(out_dir / "results.csv"), result)
        return result

    unzipdir = extract(str(path))
    try:
        md = read_model_description(unzipdir)
        vrs = {v.name: v.valueReference for v in md.modelVariables}
        u, y = [vrs["u"]], [vrs["y"]]
        values = [float(v) for v in signals["u"][:TRIVIAL_STEPS]]
        slave = FMU2Slave(
            guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench"
        )

        def via_fmu2slave_loop_decimated():
            slave.instantiate()
            slave.setupExperiment(startTime=0.0)
            slave.enterInitializationMode()
            slave.exitInitializationMode()
            kept = []
            for k in range(TRIVIAL_STEPS):
                slave.setReal(u, [values[k]])
                slave.doStep(currentCommunicationPoint=k * TRIVIAL_H, communicationStepSize=TRIVIAL_H)
                value = slave.getReal(y)[0]
                if (k + 1) % DECIMATION == 0:
                    kept.append(value)
            slave.terminate()
            slave.fmi2FreeInstance(slave.component)  # keeps the library loaded
            return np.array(kept)

        expected = signals["u"][:TRIVIAL_STEPS]  # y at t + h is the u set at t
        for label, fn in [
            ("simulate_fmu", via_simulate_fmu),
            ("simulate_fmu_write_csv", via_simulate_fmu_write_csv),
            ("fmu2slave_loop_decimated_1000", via_fmu2slave_loop_decimated),
        ]:
            figures, result = timed(fn, runs)
            results[label] = figures
            if label == "fmu2slave_loop_decimated_1000":
                np.testing.assert_array_equal(result, expected[DECIMATION - 1 :: DECIMATION], err_msg=label)
            else:
                np.testing.assert_array_equal(result["y"][1:], expected, err_msg=label)
        slave.freeLibrary()
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
        shutil.rmtree(out_dir, ignore_errors=True)
    return results


def bench_air_motor(runs: int) -> dict:
    path = air_motor_fmu()
    signals = prbs_input(read_model_description(str(path)), "valve_command", 900.0, 1050.0)
    out_dir = Path(tempfile.mkdtemp(prefix="fmpy_runner_"))
    stop = PRBS_SAMPLES * PRBS_H

    def via_simulate_fmu():
        return fmpy.simulate_fmu(str(path), start_time=0.0, stop_time=stop, output_interval=PRBS_H, input=signals)

    def via_simulate_fmu_write_csv():
        result = via_simulate_fmu()
        write_csv(str(out_dir / "results.csv"), result)
        return result

    results = {}
    try:
        for label, fn in [("simulate_fmu", via_simulate_fmu), ("simulate_fmu_write_csv", via_simulate_fmu_write_csv)]:
            figures, result = timed(fn, runs)
            results[label] = figures
            if len(result) != PRBS_SAMPLES + 1 or np.ptp(result["speed"]) == 0:
                sys.exit(f"AirMotor {label}: {len(result)} rows, or a constant speed: not the PRBS experiment")
    finally:
        shutil.rmtree(out_dir, ignore_errors=True)
    return results


def start_up(path: Path) -> None:
    """Extract, read, load, instantiate, initialise, terminate, free, unload, clean up."""
    unzipdir = extract(str(path))
    try:
        md = read_model_description(unzipdir)
        slave = FMU2Slave(
            guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench"
        )
        slave.instantiate()
        slave.setupExperiment(startTime=0.0, stopTime=1.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        slave.terminate()
        slave.freeInstance()
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)


def bench_startup(runs: int) -> dict:
    results = {}
    for model, path, h in [("Trivial", trivial_fmu(), TRIVIAL_H), ("AirMotor", air_motor_fmu(), PRBS_H)]:
        figures, _ = timed(lambda: start_up(path), runs)
        results[f"open_instantiate_initialise/{model}"] = figures
        figures, _ = timed(
            lambda: fmpy.simulate_fmu(str(path), start_time=0.0, stop_time=h, output_interval=h), runs
        )
        results[f"simulate_fmu_one_step/{model}"] = figures
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="timed runs of the 1e5-step experiments (median reported)")
    parser.add_argument("--short-runs", type=int, default=21, help="timed runs of the short ones")
    parser.add_argument("--json", type=Path, help="also write the figures as JSON")
    args = parser.parse_args()
    report = {
        "python": sys.version.split()[0],
        "fmpy": fmpy.__version__,
        "numpy": np.__version__,
        "trivial_steps": TRIVIAL_STEPS,
        "trivial_step_s": TRIVIAL_H,
        "decimation": DECIMATION,
        "prbs_samples": PRBS_SAMPLES,
        "prbs_step_s": PRBS_H,
        "trivial": bench_trivial(args.runs),
        "airmotor": bench_air_motor(args.short_runs),
        "startup": bench_startup(args.short_runs),
    }
    print(f"FMPy {report['fmpy']}, Python {report['python']}")
    for group, steps in [("trivial", TRIVIAL_STEPS), ("airmotor", PRBS_SAMPLES), ("startup", 1)]:
        for label, f in report[group].items():
            median = f["median_s"]
            per_step = f"  ({median / steps * 1e6:8.3f} us/step)" if steps > 1 else ""
            print(f"  {group:<9} {label:<40} {median * 1e3:10.3f} ms{per_step}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=2) + "\n")


if __name__ == "__main__":
    main()
