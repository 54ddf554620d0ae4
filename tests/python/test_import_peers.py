"""The importer against FMPy on the C test FMUs of tests/c_fmus that cover every FMI 3 type,
arrays and model exchange (packaged by the Rust tests: run `cargo test --workspace
--all-targets` first).

Agreement rules:
- co-simulation (Feedthrough, Matrix) and model exchange with explicit Euler on models without
  state events (VanDerPol, Dahlquist, Stair): the same arithmetic, so every recorded value
  agrees to |a - b| <= 1e-9 (1 + |b|); with state events (BouncingBall) FMPy's Euler takes
  the event at the end of the step and the runner where it is located inside it, so the
  results pass the cross-check band rule against FMPy's;
- model exchange with the runner's adaptive Dormand-Prince 5(4) against FMPy's CVode (BDF,
  root finding), both at relative tolerance 1e-6: every output passes the FMI cross-check band
  rule (crosscheck.py) with FMPy's result as the reference, and for the smooth models the
  largest difference is also within 1e-3 of the output's range; the runner exits 0 and logs no
  error.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description

from airmotor_bin import ROOT, runner_binary, target_dir
from crosscheck import passes

TOL = 1e-9


def c_fmu(name: str) -> Path:
    pattern = f"*/build/airmotor-tests-*/out/fixtures/valid/{name}.fmu"
    found = sorted(target_dir().glob(pattern), key=lambda p: p.stat().st_mtime, reverse=True)
    if not found:
        pytest.fail(f"no {pattern}: run `cargo test --workspace --all-targets` first")
    return found[0]


def run(*args: str) -> None:
    proc = subprocess.run([str(runner_binary()), *args], cwd=ROOT, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        pytest.fail(f"airmotor {' '.join(args)} exited {proc.returncode}: {proc.stderr}")
    assert "Error" not in proc.stderr, proc.stderr


def read(path: Path) -> dict[str, np.ndarray]:
    """A runner CSV: scalar columns as 1-D arrays, array columns as 2-D (rows x elements)."""
    lines = path.read_text().splitlines()
    names = [n.strip('"') for n in lines[0].split(",")]
    cells = [line.split(",") for line in lines[1:]]
    out = {}
    for j, name in enumerate(names):
        values = [[float(v) for v in row[j].split(" ")] for row in cells]
        array = np.array(values)
        out[name] = array[:, 0] if array.shape[1] == 1 else array
    return out


def close(a, b) -> bool:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= TOL * (1 + np.abs(b))))


def test_feedthrough_every_numeric_fmi3_type_agrees_with_fmpy(tmp_path: Path) -> None:
    path = c_fmu("Feedthrough")
    md = read_model_description(str(path))
    t = np.linspace(0.0, 2.0, 11)
    types = {
        "Float32_continuous_input": np.float32,
        "Float64_continuous_input": np.float64,
        "Float64_discrete_input": np.float64,
        "Int8_input": np.int8,
        "UInt8_input": np.uint8,
        "Int16_input": np.int16,
        "UInt16_input": np.uint16,
        "Int32_input": np.int32,
        "UInt32_input": np.uint32,
        "Int64_input": np.int64,
        "UInt64_input": np.uint64,
        "Boolean_input": np.bool_,
        "Enumeration_input": np.int64,
    }
    k = np.arange(len(t))
    values = {
        "Float32_continuous_input": 0.25 * k,
        "Float64_continuous_input": np.sin(t),
        "Float64_discrete_input": (k % 3) - 1.0,
        "Int8_input": (k * 30) % 256 - 128,
        "UInt8_input": (k * 25) % 256,
        "Int16_input": k * 3000 - 15000,
        "UInt16_input": k * 6000,
        "Int32_input": k * 200_000_000 - 1_000_000_000,
        "UInt32_input": k * 400_000_000,
        "Int64_input": k * 10**12 - 5 * 10**12,
        "UInt64_input": k * 10**12,
        "Boolean_input": k % 2 == 1,
        "Enumeration_input": 1 + k % 2,
    }
    signals = np.zeros(len(t), dtype=[("time", np.float64)] + [(n, ty) for n, ty in types.items()])
    signals["time"] = t
    for name, v in values.items():
        signals[name] = v
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type not in ("String", "Binary") and "array" not in v.name]
    result = fmpy.simulate_fmu(str(path), stop_time=2.0, output_interval=0.1, input=signals, output=outputs)
    csv_in = tmp_path / "in.csv"
    with open(csv_in, "w") as f:
        f.write(",".join(signals.dtype.names) + "\n")
        for row in signals:
            f.write(",".join(str(bool(x)).lower() if isinstance(x, np.bool_) else str(x) for x in row) + "\n")
    out = tmp_path / "out.csv"
    run("simulate", str(path), "--input-file", str(csv_in), "--output-file", str(out))
    ours = read(out)
    assert close(ours["time"], result["time"])
    for name in outputs:
        assert close(ours[name], result[name].astype(float)), name


def test_arrays_agree_with_fmpy(tmp_path: Path) -> None:
    # FMPy keeps the array shapes of the XML, so the structural parameters stay at their
    # start values here (the Rust tests change them).
    path = c_fmu("Matrix")
    out = tmp_path / "out.csv"
    run("simulate", str(path), "--start-value", "A=1 -1 2 0.5 0 3", "--start-value", "u=2 4 1", "--output-file", str(out))
    ours = read(out)
    start = {"A": np.array([1.0, -1.0, 2.0, 0.5, 0.0, 3.0]), "u": np.array([2.0, 4.0, 1.0])}
    result = fmpy.simulate_fmu(str(path), start_values=start, output=["y"])
    assert ours["y"].shape == (len(result), 2)
    assert close(ours["y"], result["y"])
    assert close(ours["y"][0], [1 * 2 - 1 * 4 + 2 * 1, 0.5 * 2 + 0 * 4 + 3 * 1])


ME_CASES = [
    pytest.param(version, model, id=f"{version}-{model}")
    for version in ("fmi2", "fmi3")
    for model in ("BouncingBall", "VanDerPol", "Dahlquist", "Stair")
]


def outputs_of(md) -> list[str]:
    return [v.name for v in md.modelVariables if v.causality == "output"]


@pytest.mark.parametrize("version,model", ME_CASES)
def test_model_exchange_euler_agrees_with_fmpy_euler(version: str, model: str, tmp_path: Path) -> None:
    path = c_fmu(f"{version}/{model}")
    md = read_model_description(str(path))
    exp = md.defaultExperiment
    # FMPy's Euler takes one step per output interval: both step by h.
    h = float(exp.stepSize)
    result = fmpy.simulate_fmu(str(path), fmi_type="ModelExchange", solver="Euler", output_interval=h, output=outputs_of(md), record_events=False)
    out = tmp_path / "out.csv"
    run("simulate", str(path), "--interface", "me", "--solver", "euler", "--step-size", repr(h), "--max-step", repr(h), "--output-file", str(out))
    ours = read(out)
    assert close(ours["time"], result["time"])
    for name in outputs_of(md):
        if model == "BouncingBall":
            # FMPy's Euler handles a state event at the end of the step it appears in; the
            # runner locates it inside the step: the cross-check band, not equality.
            assert passes(result["time"], result[name].astype(float), ours["time"], ours[name]), name
        else:
            assert close(ours[name], result[name].astype(float)), name


@pytest.mark.parametrize("version,model", ME_CASES)
def test_model_exchange_dopri5_agrees_with_fmpy_cvode(version: str, model: str, tmp_path: Path) -> None:
    path = c_fmu(f"{version}/{model}")
    md = read_model_description(str(path))
    exp = md.defaultExperiment
    result = fmpy.simulate_fmu(str(path), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-6, output_interval=float(exp.stepSize), output=outputs_of(md), record_events=False)
    out = tmp_path / "out.csv"
    run("simulate", str(path), "--interface", "me", "--solver", "dopri5", "--relative-tolerance", "1e-6", "--output-file", str(out))
    ours = read(out)
    for name in outputs_of(md):
        reference = result[name].astype(float)
        assert passes(result["time"], reference, ours["time"], ours[name]), f"{name} leaves the cross-check band"
        if model in ("VanDerPol", "Dahlquist"):
            span = max(float(np.ptp(reference)), 1e-12)
            gap = float(np.max(np.abs(np.interp(result["time"], ours["time"], ours[name]) - reference)))
            assert gap <= 1e-3 * span, f"{name}: differs from CVode by {gap} (range {span})"


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_the_resource_folder_agrees_with_fmpy(version: str, tmp_path: Path) -> None:
    path = c_fmu(f"{version}/Resource")
    out = tmp_path / "out.csv"
    run("simulate", str(path), "--output-file", str(out))
    result = fmpy.simulate_fmu(str(path), output=["y"])
    assert close(read(out)["y"], result["y"].astype(float))
    assert read(out)["y"][0] == 2026
