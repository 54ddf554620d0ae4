"""FMPy side of the benchmarks: the same 1000-sample PRBS experiments at 10 ms as
fmu/benches/do_step.rs (AirMotor: valve_command 900 / 1050 counts; AirMotorServo: setpoint
400 / 500 rev/min; the same 16-bit maximum-length LFSR), on the packaged FMI 2 FMUs.

Three ways of driving each experiment, each timed over several runs (median reported):
- ``simulate_fmu``: ``fmpy.simulate_fmu(<.fmu>, input=..., output=['speed'])``, the whole call
  (unzip, XML parse and validation, library load, 1000 steps, result array);
- ``simulate_fmu_preloaded``: the same with the FMU already extracted and its model description
  already read (what is left is instantiation, the loop and recording);
- ``fmu2slave_loop``: a hand-written loop on FMPy's ``FMU2Slave`` (library loaded once):
  instantiate, initialise, 1000 x (setReal, doStep, getReal), terminate, free - the closest
  match to the Rust benchmark.

The loop's speeds must equal simulate_fmu's (a check that both run the same experiment).
Usage: ``.venv/bin/python benches/fmpy_prbs.py [--runs N] [--json OUT]`` after ``cargo xtask fmu``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import sys
import time
from pathlib import Path

import fmpy
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[1]
H = 0.01
SAMPLES = 1000
EXPERIMENTS = {
    # model: (input, low, high)
    "AirMotor": ("valve_command", 900.0, 1050.0),
    "AirMotorServo": ("setpoint", 400.0, 500.0),
}


def lfsr_bits(n: int) -> np.ndarray:
    """16-bit Galois LFSR, mask 0xB400, seed 0xACE1: the Rust benchmark's sequence."""
    state, bits = 0xACE1, np.empty(n, dtype=bool)
    for k in range(n):
        bit = state & 1
        state >>= 1
        if bit:
            state ^= 0xB400
        bits[k] = bool(bit)
    return bits


def prbs_input(md, name: str, low: float, high: float) -> np.ndarray:
    """Row k (t = k h) holds the value set before step k; the last row repeats the last value.
    The other inputs are held at their start values (what the Rust benchmark leaves them at)."""
    values = np.where(lfsr_bits(SAMPLES), high, low)
    others = {v.name: float(v.start) for v in md.modelVariables if v.causality == "input" and v.name != name}
    dtype = [("time", np.float64), (name, np.float64)] + [(n, np.float64) for n in others]
    signals = np.zeros(SAMPLES + 1, dtype=dtype)
    signals["time"] = np.arange(SAMPLES + 1) * H
    signals[name][:SAMPLES] = values
    signals[name][SAMPLES] = values[-1]
    for n, start in others.items():
        signals[n] = start
    return signals


def fmu_path(model: str) -> Path:
    target = os.environ.get("CARGO_TARGET_DIR")
    path = (ROOT / target if target else ROOT / "target") / "fmu" / "fmi2" / f"{model}.fmu"
    if not path.is_file():
        sys.exit(f"{path} does not exist: run `cargo xtask fmu` first")
    return path


def timed(fn, runs: int) -> tuple[list[float], object]:
    fn()  # warm-up (page cache, imports, first dlopen)
    times, result = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return times, result


def bench_model(model: str, runs: int) -> dict:
    name, low, high = EXPERIMENTS[model]
    path = fmu_path(model)
    signals = prbs_input(read_model_description(str(path)), name, low, high)
    stop = SAMPLES * H
    results = {}

    def via_simulate_fmu():
        return fmpy.simulate_fmu(
            str(path), start_time=0.0, stop_time=stop, output_interval=H, input=signals, output=["speed"]
        )

    unzipdir = extract(str(path))
    try:
        md = read_model_description(unzipdir)

        def via_simulate_fmu_preloaded():
            return fmpy.simulate_fmu(
                unzipdir,
                start_time=0.0,
                stop_time=stop,
                output_interval=H,
                input=signals,
                output=["speed"],
                model_description=md,
                validate=False,
            )

        vrs = {v.name: v.valueReference for v in md.modelVariables}
        u, y = [vrs[name]], [vrs["speed"]]
        values = [float(v) for v in signals[name][:SAMPLES]]
        slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="bench",
        )

        def via_fmu2slave_loop():
            slave.instantiate()
            slave.setupExperiment(startTime=0.0)
            slave.enterInitializationMode()
            slave.exitInitializationMode()
            speeds = np.empty(SAMPLES)
            for k in range(SAMPLES):
                slave.setReal(u, [values[k]])
                slave.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
                speeds[k] = slave.getReal(y)[0]
            slave.terminate()
            slave.fmi2FreeInstance(slave.component)  # keeps the library loaded, unlike freeInstance()
            return speeds

        for label, fn in [
            ("simulate_fmu", via_simulate_fmu),
            ("simulate_fmu_preloaded", via_simulate_fmu_preloaded),
            ("fmu2slave_loop", via_fmu2slave_loop),
        ]:
            times, result = timed(fn, runs)
            results[label] = {"median_s": statistics.median(times), "min_s": min(times), "runs": runs}
            if label == "simulate_fmu":
                reference = result["speed"][1:]
            else:
                speeds = result if label == "fmu2slave_loop" else result["speed"][1:]
                np.testing.assert_allclose(
                    speeds, reference, rtol=1e-9, atol=1e-9, err_msg=f"{model}: {label} and simulate_fmu differ"
                )
        slave.freeLibrary()
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
    if np.ptp(reference) == 0:
        sys.exit(f"{model}: speed is constant over the PRBS experiment: the benchmark is meaningless")
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=21, help="timed runs per figure (median reported)")
    parser.add_argument("--json", type=Path, help="also write the figures as JSON")
    args = parser.parse_args()
    report = {
        "python": sys.version.split()[0],
        "fmpy": fmpy.__version__,
        "numpy": np.__version__,
        "samples": SAMPLES,
        "step_s": H,
        "models": {m: bench_model(m, args.runs) for m in EXPERIMENTS},
    }
    print(f"FMPy {report['fmpy']}, Python {report['python']}: {SAMPLES} steps of {H} s, median of {args.runs} runs")
    for model, figures in report["models"].items():
        for label, f in figures.items():
            median = f["median_s"]
            print(
                f"  {model:<14} {label:<23} {median * 1e3:9.3f} ms"
                f"  ({median / SAMPLES * 1e6:7.2f} us/step, real-time factor {SAMPLES * H / median:9.0f}x)"
            )
    if args.json:
        args.json.write_text(json.dumps(report, indent=2) + "\n")


if __name__ == "__main__":
    main()
