"""FMPy gate: our ten packaged FMUs (FMI 2.0 and 3.0 x AirMotor, SpeedController,
AirMotorServo, LinearSystem, PiController) and the C test FMUs of the tests crate (Counter FMI 2.0, Integrator FMI 3.0,
Trivial FMI 2.0) checked against an independent importer, FMPy.

For every one of our FMUs:
- ``fmpy.validation.validate_fmu`` reports no problem (XML schema and semantic rules; the C
  test FMUs too);
- ``fmpy.simulate_fmu`` with FMPy's own defaults runs, and logs no Error/Fatal message.

For every FMU, ours and the C ones, ``airmotor simulate`` (the runner's command line, the
binary in ``$AIRMOTOR_BIN`` or else the newest of ``target/{debug,release}/airmotor``) and
``fmpy.simulate_fmu`` on the same FMU and the same input CSV give the same numeric outputs
(Float64, Int32 and Boolean), at the same times, to 1e-9 absolute + relative: over the default
experiment with an input sampled at every communication point for our FMUs and Counter, and
with an input table off the communication grid for Integrator and Trivial, so that both
importers interpolate it linearly. With ``--start-value`` / ``start_values`` (Float64, Int32 and
String) and ``--output-variable`` / ``output`` (outputs, inputs and parameters) the two agree
as well, and the start values change the result. One convention differs, on purpose: a
recorded input that the input file drives is, in the runner, the value applied from the row's
time on, and in FMPy the value the FMU held over the step that ended there, so the runner's
row k is compared with FMPy's row k + 1.

A last test makes sure the log check is not vacuous: an out-of-range input must reach FMPy's
logger as an Error.

No expected trajectory is written here: the physics is still being calibrated; the reference
is always the other importer. Our FMUs must have been built with ``cargo xtask fmu``; the C
test FMUs are packaged under ``target/*/build/airmotor-tests-*/out/fixtures/valid/`` by the
Rust tests and benchmarks that use them (``cargo test --workspace --all-targets``).
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import fmpy
import numpy as np
import pytest
from airmotor_bin import runner_binary, target_dir
from fmpy import read_model_description
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
VERSIONS = ("fmi2", "fmi3")
MODELS = ("AirMotor", "SpeedController", "AirMotorServo", "LinearSystem", "PiController")
CASES = [pytest.param(v, m, id=f"{v}-{m}") for v in VERSIONS for m in MODELS]
# The C test FMUs of tests/c_fmus, by name: their FMI version.
C_FMUS = {"Counter": "fmi2", "Integrator": "fmi3", "Trivial": "fmi2"}
C_CASES = [pytest.param(name, id=f"{version}-{name}") for name, version in C_FMUS.items()]

# Tolerance of the FMPy / runner comparison: |a - b| <= ATOL + RTOL * |b|.
RTOL = 1e-9
ATOL = 1e-9
# fmi2Status / fmi3Status: OK 0, Warning 1, Discard 2, Error 3, Fatal 4.
STATUS_ERROR = 3
SEED = 20240611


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


def c_fmu_path(name: str) -> Path:
    """The newest packaged C test FMU (fmu_host::fixtures::c_fmu writes it); missing fails."""
    pattern = f"*/build/airmotor-tests-*/out/fixtures/valid/{name}.fmu"
    found = sorted(target_dir().glob(pattern), key=lambda p: p.stat().st_mtime, reverse=True)
    if not found:
        pytest.fail(
            f"no {target_dir()}/{pattern}: the Rust tests and benchmarks package the C test FMUs;"
            " run `cargo test --workspace --all-targets` first"
        )
    return found[0]


def any_fmu_path(name: str, version: str) -> Path:
    return c_fmu_path(name) if name in C_FMUS else fmu_path(version, name)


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


# The types the runner exchanges and records as numbers (FMI 2 and FMI 3 names).
NUMERIC_TYPES = ("Real", "Float64", "Integer", "Int32", "Enumeration", "Boolean")


def numeric_outputs(md) -> list[str]:
    """The outputs `airmotor simulate` records by default: every one that is not a String."""
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type in NUMERIC_TYPES]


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


def linear_system_input(t: np.ndarray, h: float, md) -> np.ndarray:
    rng = np.random.default_rng(SEED + 5)
    return structured(t, {"u": prbs_hold(rng, len(t), -1.0, 2.0, max(1, int(round(0.2 / h))))})


def pi_controller_input(t: np.ndarray, h: float, md) -> np.ndarray:
    """A set-point staircase and a measurement that lags it, so the output saturates at times
    and the integral has to be held back."""
    rng = np.random.default_rng(SEED + 6)
    setpoint = staircase(len(t), [0.1, -0.05, 0.2])
    measured = np.convolve(setpoint, np.full(500, 1.0 / 500), mode="full")[: len(t)]
    dither = prbs_hold(rng, len(t), -0.01, 0.01, max(1, int(round(0.05 / h))))
    return structured(
        t,
        {"setpoint": setpoint, "measurement": measured + dither, "feed_forward": np.full(len(t), 0.01)},
    )


def counter_input(t: np.ndarray, h: float, md) -> np.ndarray:
    """`enabled` (a discrete Boolean) switching on communication points only: FMPy would add
    a step at a switch between them, which the runner does not."""
    rng = np.random.default_rng(SEED + 2)
    return structured(t, {"enabled": prbs_hold(rng, len(t), 0.0, 1.0, 1)})


def off_grid_input(name: str, seed: int):
    """A continuous input on its own time base, 0.037 s apart (off the communication grid) and
    past the stop time, so both importers interpolate it linearly at every communication point."""

    def make(t: np.ndarray, h: float, md) -> np.ndarray:
        rng = np.random.default_rng(seed)
        dt = 0.037
        table_t = t[0] + dt * np.arange(int(np.ceil((t[-1] - t[0]) / dt)) + 1)
        assert table_t[-1] >= t[-1]
        values = np.sin(2 * np.pi * 1.3 * table_t) + rng.normal(0.0, 0.2, len(table_t))
        return structured(table_t, {name: values})

    return make


INPUTS = {
    "AirMotor": air_motor_input,
    "SpeedController": speed_controller_input,
    "AirMotorServo": air_motor_servo_input,
    "LinearSystem": linear_system_input,
    "PiController": pi_controller_input,
    "Counter": counter_input,
    "Integrator": off_grid_input("u", SEED + 3),
    "Trivial": off_grid_input("u", SEED + 4),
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


def runner(*args: str) -> subprocess.CompletedProcess:
    """Runs `airmotor ARGS`; a non-zero exit fails the test with its output."""
    command = [str(runner_binary()), *args]
    proc = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        pytest.fail(
            f"`{' '.join(command)}` exited with {proc.returncode}\n"
            f"stdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
        )
    return proc


def as_float(column: np.ndarray) -> np.ndarray:
    """An FMPy result column (float, int or bool) as float64."""
    return np.asarray(column, dtype=np.float64)


def assert_same_results(
    label: str, names: list[str], table: np.ndarray, result: np.ndarray, t: np.ndarray, driven: tuple[str, ...] = ()
) -> None:
    """Every runner column equals FMPy's at every row, at the expected times.

    `driven` names the inputs driven from the input file. FMPy records such an input as the
    FMU holds it after the step, the value applied over the step just ended; the runner
    records the value applied from the row's time on (so that input and output line up for
    identification, runner/src/master.rs): its row k is FMPy's row k + 1.
    """
    assert names[0] == "time", f"{label}: the first column is {names[0]!r}, not time"
    assert len(set(names)) == len(names), f"{label}: duplicate columns in {names}"
    assert len(result) == len(t), f"{label}: FMPy recorded {len(result)} rows, expected {len(t)}"
    assert table.shape[0] == len(t), f"{label}: the runner wrote {table.shape[0]} rows, expected {len(t)}"
    np.testing.assert_allclose(result["time"], t, rtol=0, atol=1e-12, err_msg=f"{label}: FMPy times")
    np.testing.assert_allclose(table[:, 0], t, rtol=0, atol=1e-12, err_msg=f"{label}: runner times")
    for i, name in enumerate(names[1:], start=1):
        assert name in result.dtype.names, f"{label}: FMPy did not record `{name}`"
        ours, theirs = table[:, i], as_float(result[name])
        if name in driven:
            ours, theirs = ours[:-1], theirs[1:]
        np.testing.assert_allclose(
            ours,
            theirs,
            rtol=RTOL,
            atol=ATOL,
            err_msg=f"{label}: `{name}` differs between airmotor simulate and FMPy",
        )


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


@pytest.mark.parametrize("name", C_CASES)
def test_validate_c_fmu_reports_no_problem(name: str) -> None:
    problems = validate_fmu(str(c_fmu_path(name)))
    assert problems == [], "fmpy.validation.validate_fmu:\n" + "\n".join(map(str, problems))


SIMULATE_CASES = CASES + [pytest.param(C_FMUS[name], name, id=f"{C_FMUS[name]}-{name}") for name in C_FMUS]


@pytest.mark.parametrize("version,model", SIMULATE_CASES)
def test_fmpy_and_runner_simulate_agree(version: str, model: str, tmp_path: Path) -> None:
    path = any_fmu_path(model, version)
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
    if model not in C_FMUS:
        assert log.entries, "debug logging is on, yet the FMU sent FMPy's logger nothing"

    # The runner on the same FMU and the same table, over its own reading of the default
    # experiment, recording its default: every numeric output.
    csv_in = tmp_path / "input.csv"
    csv_out = tmp_path / "runner.csv"
    write_csv(csv_in, signals)
    runner("simulate", str(path), "--input-file", str(csv_in), "--output-file", str(csv_out))
    names, table = read_csv(csv_out)

    outputs = numeric_outputs(md)
    assert set(names[1:]) == set(outputs), f"the runner wrote {names[1:]}, the numeric outputs are {outputs}"
    assert_same_results(f"{version}/{model}", names, table, result, t)
    # The comparison means something only if the run is not flat.
    assert any(np.ptp(as_float(result[n])) > 0 for n in outputs), "every output is constant over the run"


# start_values / --start-value, output / --output-variable: per FMU, the inputs driven, the
# start values (Float64, Int32, String; inputs and parameters) and the variables recorded
# (outputs, driven and undriven inputs, parameters), in the order the runner must write them.
START_VALUE_CASES = {
    "AirMotor": (
        ["valve_command"],
        {"inertia": 0.009, "supply_pressure": 5.5, "dead_band": 690.0},
        ["speed", "chamber_pressure", "valve_command", "supply_pressure", "inertia"],
    ),
    "Counter": (["enabled"], {"period": 0.05, "label": "gate"}, ["x", "counter", "period", "enabled"]),
    # G(s) = 2 / (s^2 + 0.8 s + 4) instead of the default integrator.
    "LinearSystem": (["u"], {"order": 2, "num0": 2.0, "den0": 4.0, "den1": 0.8, "den2": 1.0}, ["y", "u", "order"]),
    # Back-calculation instead of conditional integration.
    "PiController": (
        ["setpoint", "measurement"],
        {"antiwindup": 2, "tracking_time": 0.05, "kp": 1.5},
        ["u", "integral", "error", "antiwindup"],
    ),
    "Integrator": ([], {"h": 0.003, "k": 7, "u": -0.5, "name": "gate"}, ["n", "y", "k", "positive"]),
}


@pytest.mark.parametrize(
    "version,model",
    [
        pytest.param("fmi2", "AirMotor", id="fmi2-AirMotor"),
        pytest.param("fmi3", "AirMotor", id="fmi3-AirMotor"),
        pytest.param("fmi2", "Counter", id="fmi2-Counter"),
        pytest.param("fmi3", "LinearSystem", id="fmi3-LinearSystem"),
        pytest.param("fmi2", "PiController", id="fmi2-PiController"),
        pytest.param("fmi3", "Integrator", id="fmi3-Integrator"),
    ],
)
def test_start_values_and_output_variables_agree_with_fmpy(version: str, model: str, tmp_path: Path) -> None:
    path = any_fmu_path(model, version)
    md = read_model_description(str(path))
    start, stop, h = default_experiment(md)
    t = communication_points(start, stop, h)
    driven, start_values, output = START_VALUE_CASES[model]
    for name in [*start_values, *output]:
        variable(md, name)  # the FMU declares it
    args = ["simulate", str(path)]
    fmpy_input = None
    if driven:
        signals = INPUTS[model](t, h, md)
        signals = structured(signals["time"], {n: signals[n] for n in driven})
        csv_in = tmp_path / "input.csv"
        write_csv(csv_in, signals)
        args += ["--input-file", str(csv_in)]
        fmpy_input = signals

    log = LogCollector()
    result = fmpy.simulate_fmu(
        str(path),
        start_time=start,
        stop_time=stop,
        output_interval=h,
        input=fmpy_input,
        start_values=start_values,
        output=output,
        debug_logging=True,
        logger=log,
    )
    assert log.errors() == [], f"Error messages logged under FMPy: {log.errors()}"

    outputs = [a for name in output for a in ("--output-variable", name)]
    csv_out = tmp_path / "runner.csv"
    starts = [a for name, value in start_values.items() for a in ("--start-value", f"{name}={value}")]
    runner(*args, *outputs, *starts, "--output-file", str(csv_out))
    names, table = read_csv(csv_out)
    assert names == ["time", *output], f"the runner wrote {names}, asked for {output}"
    assert_same_results(f"{version}/{model} with start values", names, table, result, t, tuple(driven))

    # The start values must matter: the same run without them differs.
    default_out = tmp_path / "default.csv"
    runner(*args, *outputs, "--output-file", str(default_out))
    _, default = read_csv(default_out)
    assert default.shape == table.shape
    assert not np.allclose(default[:, 1:], table[:, 1:], rtol=RTOL, atol=ATOL), "the start values changed nothing"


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
