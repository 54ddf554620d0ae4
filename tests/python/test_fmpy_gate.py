"""FMPy gate: our six packaged FMUs (FMI 2.0 and 3.0 x AirMotor, SpeedController,
AirMotorServo) checked by an independent importer, FMPy.

For every FMU:
- ``fmpy.validation.validate_fmu`` reports no problem (XML schema and semantic rules);
- ``fmpy.simulate_fmu`` with FMPy's own defaults runs, and logs no Error/Fatal message;
- ``fmpy.simulate_fmu`` over the default experiment with an input signal (sampled at every
  communication point, so interpolation is exact and there are no input events) gives the same
  outputs, at the same times, as ``cargo xtask simulate`` (our Rust host) on the same input
  CSV, to 1e-9 absolute + relative, with no Error message logged.

A last test makes sure the log check is not vacuous: an out-of-range input must reach FMPy's
logger as an Error.

No expected trajectory is written here: the physics is still being calibrated; the reference
is always the other importer. The FMUs must have been built with ``cargo xtask fmu``.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
VERSIONS = ("fmi2", "fmi3")
MODELS = ("AirMotor", "SpeedController", "AirMotorServo")
CASES = [pytest.param(v, m, id=f"{v}-{m}") for v in VERSIONS for m in MODELS]

# Tolerance of the FMPy / xtask comparison: |a - b| <= ATOL + RTOL * |b|.
RTOL = 1e-9
ATOL = 1e-9
# fmi2Status / fmi3Status: OK 0, Warning 1, Discard 2, Error 3, Fatal 4.
STATUS_ERROR = 3
SEED = 20240611


def target_dir() -> Path:
    """Cargo's target directory (CARGO_TARGET_DIR is relative to the repo root, where cargo runs)."""
    target = os.environ.get("CARGO_TARGET_DIR")
    return ROOT / target if target else ROOT / "target"


def fmu_path(version: str, model: str) -> Path:
    """The packaged FMU; a missing one fails the test (never skips it)."""
    path = target_dir() / "fmu" / version / f"{model}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} does not exist: build the FMUs first with `cargo xtask fmu`")
    return path


class LogCollector:
    """An FMPy `logger` callback that records every message the FMU sends.

    FMI 2 calls it as (componentEnvironment, instanceName, status, category, message), with the
    message already formatted by FMPy's proxy; FMI 3 as (instanceEnvironment, status, category,
    message). The last three arguments are the same in both.
    """

    def __init__(self) -> None:
        self.entries: list[tuple[int, str, str]] = []

    def __call__(self, *args) -> None:
        status, category, message = args[-3:]
        self.entries.append((int(status), _text(category), _text(message)))

    def errors(self) -> list[tuple[int, str, str]]:
        return [e for e in self.entries if e[0] >= STATUS_ERROR]


def _text(value) -> str:
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    return "" if value is None else str(value)


def default_experiment(md) -> tuple[float, float, float]:
    exp = md.defaultExperiment
    assert exp is not None, "the FMU declares no DefaultExperiment"
    return float(exp.startTime), float(exp.stopTime), float(exp.stepSize)


def communication_points(start: float, stop: float, h: float) -> np.ndarray:
    """start + k h for k = 0..n, as FMPy (and our host) compute them: no accumulated drift."""
    n = int(round((stop - start) / h))
    assert abs(start + n * h - stop) < 1e-9 * max(1.0, abs(stop)), "stop is not on the step grid"
    return start + np.arange(n + 1) * h


def variable(md, name: str):
    for v in md.modelVariables:
        if v.name == name:
            return v
    raise AssertionError(f"{md.modelName} declares no variable `{name}`")


def float_outputs(md) -> list[str]:
    return [
        v.name
        for v in md.modelVariables
        if v.causality == "output" and v.type in ("Real", "Float64")
    ]


def staircase(n: int, levels: list[float]) -> np.ndarray:
    """Equal-length steps through `levels` over n samples."""
    index = (np.arange(n) * len(levels)) // n
    return np.asarray(levels, dtype=float)[index]


def prbs_hold(rng: np.random.Generator, n: int, low: float, high: float, hold: int) -> np.ndarray:
    """Alternates low/high, each level held for a random multiple (1..5) of `hold` samples."""
    values = np.empty(n)
    k, level = 0, low
    while k < n:
        length = int(rng.integers(1, 6)) * hold
        values[k : k + length] = level
        k += length
        level = high if level == low else low
    return values


def structured(t: np.ndarray, columns: dict[str, np.ndarray]) -> np.ndarray:
    dtype = [("time", np.float64)] + [(name, np.float64) for name in columns]
    signals = np.zeros(len(t), dtype=dtype)
    signals["time"] = t
    for name, values in columns.items():
        signals[name] = values
    return signals


def air_motor_input(t: np.ndarray, h: float, md) -> np.ndarray:
    rng = np.random.default_rng(SEED)
    hold = max(1, int(round(0.1 / h)))  # 0.1 s
    supply = float(variable(md, "supply_pressure").start)
    return structured(
        t,
        {
            "valve_command": prbs_hold(rng, len(t), 900.0, 1050.0, hold),
            "load_torque": np.zeros(len(t)),
            "supply_pressure": np.full(len(t), supply),
        },
    )


def speed_controller_input(t: np.ndarray, h: float, md) -> np.ndarray:
    rng = np.random.default_rng(SEED + 1)
    setpoint = staircase(len(t), [200.0, 450.0, 620.0, 300.0])
    # A plausible measurement: 800 counts at rest, about one count per rev/min, following the
    # set-point through a first-order lag (0.4 s), with a +-15 count PRBS on top.
    lag = np.empty(len(t))
    y, a = 0.0, h / 0.4
    for k, s in enumerate(setpoint):
        lag[k] = y
        y += a * (s - y)
    dither = prbs_hold(rng, len(t), -15.0, 15.0, max(1, int(round(0.05 / h))))
    adc = variable(md, "measured_adc")
    low = float(adc.min) if adc.min is not None else 0.0
    high = float(adc.max) if adc.max is not None else 4095.0
    measured = np.clip(800.0 + lag + dither, low, high)
    return structured(t, {"setpoint": setpoint, "measured_adc": measured})


def air_motor_servo_input(t: np.ndarray, h: float, md) -> np.ndarray:
    return structured(
        t,
        {
            "setpoint": staircase(len(t), [200.0, 450.0, 620.0]),
            "load_torque": np.zeros(len(t)),
        },
    )


INPUTS = {
    "AirMotor": air_motor_input,
    "SpeedController": speed_controller_input,
    "AirMotorServo": air_motor_servo_input,
}


def write_csv(path: Path, signals: np.ndarray) -> None:
    names = signals.dtype.names
    lines = [",".join(f'"{n}"' for n in names)]
    for row in signals:
        lines.append(",".join(repr(float(row[n])) for n in names))
    path.write_text("\n".join(lines) + "\n")


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    lines = [line for line in path.read_text().splitlines() if line.strip()]
    assert lines, f"{path} is empty"
    names = [n.strip().strip('"') for n in lines[0].split(",")]
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    for i, row in enumerate(rows):
        assert len(row) == len(names), f"{path}: line {i + 2} has {len(row)} values, header {len(names)}"
    return names, np.array(rows, dtype=float).reshape(len(rows), len(names))


def xtask(*args: str) -> subprocess.CompletedProcess:
    cargo = os.environ.get("CARGO", "cargo")
    proc = subprocess.run(
        [cargo, "xtask", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=900,
    )
    if proc.returncode != 0:
        pytest.fail(
            f"`cargo xtask {' '.join(args)}` exited with {proc.returncode}\n"
            f"stdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
        )
    return proc


@pytest.mark.parametrize("version,model", CASES)
def test_validate_fmu_reports_no_problem(version: str, model: str) -> None:
    path = fmu_path(version, model)
    problems = validate_fmu(str(path))
    assert problems == [], "fmpy.validation.validate_fmu:\n" + "\n".join(map(str, problems))


@pytest.mark.parametrize("version,model", CASES)
def test_simulate_fmu_with_fmpy_defaults(version: str, model: str) -> None:
    path = fmu_path(version, model)
    md = read_model_description(str(path))
    start, stop, _ = default_experiment(md)
    log = LogCollector()
    result = fmpy.simulate_fmu(str(path), debug_logging=True, logger=log)
    assert log.errors() == [], f"Error messages logged: {log.errors()}"
    assert log.entries, "debug logging is on, yet the FMU sent FMPy's logger nothing"
    time = result["time"]
    assert len(time) >= 2
    assert time[0] == start
    assert abs(time[-1] - stop) <= 1e-9 * max(1.0, abs(stop))
    assert np.all(np.diff(time) > 0), "result times are not strictly increasing"
    outputs = float_outputs(md)
    assert outputs, "the FMU declares no Float64 output"
    for name in outputs:
        assert np.all(np.isfinite(result[name])), f"{name} has non-finite values"


@pytest.mark.parametrize("version,model", CASES)
def test_fmpy_and_xtask_simulate_agree(version: str, model: str, tmp_path: Path) -> None:
    path = fmu_path(version, model)
    md = read_model_description(str(path))
    start, stop, h = default_experiment(md)
    t = communication_points(start, stop, h)
    signals = INPUTS[model](t, h, md)
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    assert set(signals.dtype.names[1:]) <= inputs, "the test drives a variable that is no input"

    # FMPy over the default experiment, recording every communication point.
    log = LogCollector()
    result = fmpy.simulate_fmu(
        str(path),
        start_time=start,
        stop_time=stop,
        output_interval=h,
        input=signals,
        debug_logging=True,
        logger=log,
    )
    assert log.errors() == [], f"Error messages logged under FMPy: {log.errors()}"
    assert log.entries, "debug logging is on, yet the FMU sent FMPy's logger nothing"

    # Our host on the same FMU and the same table, over its own reading of the default experiment.
    csv_in = tmp_path / "input.csv"
    csv_out = tmp_path / "xtask.csv"
    write_csv(csv_in, signals)
    xtask("simulate", str(path), "--input", str(csv_in), "--output", str(csv_out))
    names, table = read_csv(csv_out)

    outputs = float_outputs(md)
    assert names[0] == "time"
    assert len(set(names)) == len(names), f"duplicate columns in {names}"
    assert set(names[1:]) == set(outputs), f"xtask wrote {names[1:]}, the Float64 outputs are {outputs}"

    assert len(result) == len(t), f"FMPy recorded {len(result)} rows, expected {len(t)}"
    assert table.shape[0] == len(t), f"xtask wrote {table.shape[0]} rows, expected {len(t)}"
    np.testing.assert_allclose(result["time"], t, rtol=0, atol=1e-12, err_msg="FMPy times")
    np.testing.assert_allclose(table[:, 0], t, rtol=0, atol=1e-12, err_msg="xtask times")
    for i, name in enumerate(names[1:], start=1):
        np.testing.assert_allclose(
            table[:, i],
            result[name],
            rtol=RTOL,
            atol=ATOL,
            err_msg=f"{version}/{model}: `{name}` differs between xtask simulate and FMPy",
        )
    # The comparison means something only if the run is not flat.
    assert any(np.ptp(result[n]) > 0 for n in outputs), "every output is constant over the run"


@pytest.mark.parametrize("version", VERSIONS)
def test_logger_sees_errors(version: str) -> None:
    """The Error checks above can fail: a value above its max must reach FMPy's logger."""
    path = fmu_path(version, "AirMotor")
    md = read_model_description(str(path))
    start, _, h = default_experiment(md)
    valve = variable(md, "valve_command")
    assert valve.max is not None
    t = communication_points(start, start + 10 * h, h)
    signals = structured(t, {"valve_command": np.full(len(t), 2.0 * float(valve.max) + 1.0)})
    log = LogCollector()
    with pytest.raises(Exception):
        fmpy.simulate_fmu(
            str(path), stop_time=t[-1], output_interval=h, input=signals, debug_logging=False, logger=log
        )
    assert any("valve_command" in message for _, _, message in log.errors()), (
        f"no Error message naming valve_command was logged: {log.entries}"
    )
