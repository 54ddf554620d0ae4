"""Peers of `airmotor design` (runner/src/design.rs, design/): the pole-placement solution and
its robustness figures recomputed with numpy's polynomial arithmetic and python-control 0.10,
and a designed controller run in FMPy against `airmotor run`.

For models generated here with numpy (seeded; ARX/ARMAX of orders 1 to 3, delays 1 and 2, an
observer polynomial, every T mode), `airmotor design` writes a SpeedController parameter file
and a JSON report. Checked, independently of the Rust code:

- the desired polynomial P, built in numpy from the targets (dominant pair exp(s Ts) of the
  natural frequency and damping, auxiliary poles, the model's C when it is the observer);
- the Diophantine equation `A (1 - q^-1) R' + q^-nk B S = P` with the written R', S, coefficient
  by coefficient to 1e-9 (numpy.convolve: polynomials in q^-1 multiply like any others; numpy.polymul would drop the leading zeros of a delay);
- T: S(1), P_F P_D(1) / B(1) or P / B(1) as asked;
- gain, phase and modulus ("stability") margins against `control.stability_margins` with the
  polynomial method on the loop L = q^-nk B S / (A R). That method finds the crossings as
  roots of a polynomial of doubled degree, accurate here to about 1e-7 (|L| - 1 = 2e-7 at its
  gain crossover of the default medium design), so the figures must agree to 1e-6; and
  python-control's own evaluation of L at the frequencies the report gives confirms ours to
  1e-9: |L| = 1 at the gain crossover with the phase margin 180 + arg L, L real at the phase
  crossover with the gain margin 1/|L|, |1 + L| the modulus margin, no larger than any of
  python-control's local minima. The delay margin is checked as phase margin / crossover
  frequency, the closed-loop poles against numpy.roots.

Then a design from the default plant's medium and high models with other targets (and T in
dominant mode for the high region) is run in the closed-loop FMU (AirMotorServo) twice: by
`airmotor run` with the parameter file on the unit, and by FMPy with the same values as start
values and the runner's recorded set-point as input; speed, command and region agree to 1e-9.
"""

from __future__ import annotations

import json
import subprocess
import tomllib
from pathlib import Path

import control
import fmpy
import numpy as np
import pytest
from airmotor_bin import ROOT, runner_binary, target_dir

RTOL_MARGIN = 1e-9  # our figures, checked with python-control's evaluation of L
RTOL_PEER = 1e-6  # python-control's polynomial-root crossings against ours
ATOL_POLY = 1e-9
SEED = 20261216


def airmotor(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    command = [str(runner_binary()), *args]
    proc = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        pytest.fail(f"`{' '.join(command)}` exited with {proc.returncode}\n{proc.stdout}\n{proc.stderr}")
    return proc


def model_json(a, b, c, nk: int, kind: str) -> str:
    return json.dumps(
        {
            "kind": kind,
            "orders": {"na": len(a), "nb": len(b), "nc": len(c), "nf": 0, "nk": nk},
            "a": list(map(float, a)),
            "b": list(map(float, b)),
            "c": list(map(float, c)),
            "f": [],
            "covariance": None,
            "noise_variance": 0.0,
            "input_scaling": {"offset": 0.0, "scale": 1.0},
            "output_scaling": {"offset": 0.0, "scale": 1.0},
            "convention": "A(q) y(t) = B(q)/F(q) u(t-nk) + C(q) e(t)",
        }
    )


def stable_poly(rng: np.random.Generator, n: int, low: float, high: float) -> np.ndarray:
    """A monic polynomial in q^-1 with n real roots drawn in [low, high)."""
    return np.poly(rng.uniform(low, high, n))


def cases() -> list[dict]:
    rng = np.random.default_rng(SEED)
    out = [
        # The default plant's medium model (10 ms), the default targets.
        dict(
            name="medium_default",
            a=[-1.774097, 0.7780964], b=[-7.859140e-4, 4.149995e-3], c=[], nk=1, ts=0.01,
            wn=4.0, zeta=0.9, aux=[0.8, 0.8], t="static", observer=False,
        ),
    ]
    for k, (na, nb, nk, nc, t, observer) in enumerate(
        [(1, 1, 1, 0, "static", False), (2, 3, 1, 1, "dominant", True), (3, 3, 2, 0, "poles", False),
         (3, 2, 2, 2, "dominant", True), (2, 2, 1, 0, "poles", False)]
    ):
        a = stable_poly(rng, na, 0.3, 0.95)[1:]
        b = rng.uniform(0.2, 1.0, nb) * rng.choice([1.0, 1.0, -0.3], nb)
        b[0] = abs(b[0]) + 0.1
        c = stable_poly(rng, nc, -0.5, 0.6)[1:] if nc else np.array([])
        out.append(
            dict(
                name=f"random_{k}_{na}{nb}{nk}",
                a=a, b=b * 0.05, c=c, nk=nk, ts=0.05,
                wn=float(rng.uniform(1.5, 4.0)), zeta=float(rng.uniform(0.6, 1.0)),
                aux=list(rng.uniform(0.2, 0.7, int(rng.integers(0, 3)))), t=t, observer=observer,
            )
        )
    return out


def desired(case: dict) -> tuple[np.ndarray, np.ndarray]:
    """P_D and P_F in numpy: exp(s Ts) of the dominant pair; auxiliary poles; C as observer."""
    wn, zeta, ts = case["wn"], case["zeta"], case["ts"]
    if zeta < 1.0:
        s = -zeta * wn + 1j * wn * np.sqrt(1.0 - zeta * zeta)
        pd = np.real(np.poly([np.exp(s * ts), np.exp(np.conj(s) * ts)]))
    else:
        r = np.sqrt(zeta * zeta - 1.0)
        pd = np.poly([np.exp(-wn * (zeta - r) * ts), np.exp(-wn * (zeta + r) * ts)])
    pf = np.poly(case["aux"]) if case["aux"] else np.array([1.0])
    if case["observer"] and len(case["c"]):
        pf = np.convolve(pf, np.concatenate([[1.0], case["c"]]))
    return pd, pf


def padded_sum(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """x + y for coefficient lists from q^0 (not numpy's highest-first polyadd)."""
    n = max(len(x), len(y))
    return np.pad(x, (0, n - len(x))) + np.pad(y, (0, n - len(y)))


def trim(x: np.ndarray) -> np.ndarray:
    nz = np.nonzero(np.abs(x) > 0)[0]
    return x[: nz[-1] + 1] if len(nz) else x[:1]


@pytest.fixture(scope="module")
def designs(tmp_path_factory) -> list[tuple[dict, dict, dict]]:
    """Each case designed by `airmotor design`: (case, parameters, report)."""
    out = []
    for case in cases():
        d = tmp_path_factory.mktemp(case["name"])
        (d / "model.json").write_text(model_json(case["a"], case["b"], case["c"], case["nk"], "armax"))
        aux = ", ".join(repr(float(x)) for x in case["aux"])
        (d / "targets.toml").write_text(
            f"sample_period = {case['ts']}\nmodel_output = \"rpm\"\n\n[medium]\nmodel = \"model.json\"\n"
            f"natural_frequency = {case['wn']!r}\ndamping = {case['zeta']!r}\nauxiliary = [{aux}]\n"
            f"t = \"{case['t']}\"\nobserver = {'true' if case['observer'] else 'false'}\n"
        )
        airmotor("design", "--targets", "targets.toml", "--out", "p.toml", "--report", "r.json", cwd=d)
        params = tomllib.loads((d / "p.toml").read_text())
        assert params["model"] == "SpeedController"
        out.append((case, params["parameters"], json.loads((d / "r.json").read_text())))
    return out


def controller(p: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """R', S, T of the medium region from a parameter file."""
    nr, ns = p["medium_nr"], p["medium_ns"]
    r_prime = np.array([1.0] + [p[f"medium_r{i}"] for i in range(1, nr + 1)])
    s = np.array([p[f"medium_s{i}"] for i in range(ns + 1)])
    if p["medium_t_from_s"]:
        t = np.array([s.sum()])
    else:
        t = np.array([p[f"medium_t{i}"] for i in range(p["medium_nt"] + 1)])
    return r_prime, s, t


def plant(case: dict) -> tuple[np.ndarray, np.ndarray]:
    a = np.concatenate([[1.0], case["a"]])
    bd = np.concatenate([np.zeros(case["nk"]), case["b"]])
    return a, bd


def test_closed_loop_polynomial_is_the_desired_one(designs) -> None:
    assert len(designs) == 6
    for case, p, _ in designs:
        r_prime, s, _ = controller(p)
        a, bd = plant(case)
        pd, pf = desired(case)
        want = np.convolve(pd, pf)
        got = padded_sum(np.convolve(np.convolve(a, [1.0, -1.0]), r_prime), np.convolve(bd, s))
        got, want = trim(got), trim(want)
        n = max(len(got), len(want))
        np.testing.assert_allclose(
            np.pad(got, (0, n - len(got))), np.pad(want, (0, n - len(want))), rtol=0, atol=ATOL_POLY,
            err_msg=f"{case['name']}: A (1 - q^-1) R' + q^-nk B S != P",
        )
        # The minimal degrees: deg S = na, deg R' = max(nk + nb - 2, deg P - na - 1).
        assert len(s) - 1 == len(case["a"]), case["name"]
        assert len(r_prime) - 1 == max(case["nk"] + len(case["b"]) - 2, len(want) - 1 - len(case["a"]) - 1)


def test_t_is_chosen_as_asked(designs) -> None:
    for case, p, _ in designs:
        _, s, t = controller(p)
        pd, pf = desired(case)
        b1 = float(np.sum(case["b"]))
        want = {
            "static": np.array([s.sum()]),
            "dominant": pf * pd.sum() / b1,
            "poles": np.convolve(pd, pf) / b1,
        }[case["t"]]
        np.testing.assert_allclose(trim(t), trim(want), rtol=1e-9, atol=1e-12, err_msg=case["name"])
        # Unit static gain whatever the mode: B(1) T(1) / P(1) = 1.
        assert abs(b1 * t.sum() / np.convolve(pd, pf).sum() - 1.0) < 1e-9, case["name"]


def loop_tf(case: dict, p: dict) -> control.TransferFunction:
    """L = q^-nk B S / (A R) as a discrete transfer function in z (both padded to one length,
    so the common power of z cancels)."""
    r_prime, s, _ = controller(p)
    a, bd = plant(case)
    num = np.convolve(bd, s)
    den = np.convolve(np.convolve(a, [1.0, -1.0]), r_prime)
    n = max(len(num), len(den))
    return control.tf(np.pad(num, (0, n - len(num))), np.pad(den, (0, n - len(den))), case["ts"])


def test_margins_equal_python_control(designs) -> None:
    for case, p, report in designs:
        rb = report["design"]["medium"]["robustness"]
        L = loop_tf(case, p)
        gm, pm, sm, wpc, wgc, wms = control.stability_margins(L, returnall=True, method="poly")
        gm, pm, sm = np.atleast_1d(gm), np.atleast_1d(pm), np.atleast_1d(sm)
        # At w = 0 the integrator makes L infinite; python-control may report a "crossing" at
        # w ~ 0 there (gain margin ~ 1e-8). The report's grid starts above 0: drop those.
        gm = gm[np.atleast_1d(wpc) > 1e-6 / case["ts"]]
        label = case["name"]
        ts = case["ts"]

        def at(w: float) -> complex:
            return complex(L(np.exp(1j * w * ts)))

        # Modulus margin: no larger than python-control's smallest local minimum of |1 + L|, equal
        # to it within its accuracy, and |1 + L| where the report says.
        assert len(sm), f"{label}: python-control found no stability margin"
        assert rb["modulus_margin"] <= float(np.min(sm)) * (1 + 1e-9), label
        assert rb["modulus_margin"] == pytest.approx(float(np.min(sm)), rel=RTOL_PEER), label
        w_ms = rb["modulus_margin_frequency"]
        assert abs(1 + at(w_ms)) == pytest.approx(rb["modulus_margin"], rel=RTOL_MARGIN), label
        # Phase margin: the smallest over the gain crossovers; delay margin PM / w.
        if len(pm):
            assert rb["phase_margin_deg"] == pytest.approx(float(np.min(pm)), rel=RTOL_PEER), label
            w_gc = rb["gain_crossover_frequency"]
            assert abs(abs(at(w_gc)) - 1.0) < RTOL_MARGIN, label
            phase = np.remainder(np.angle(at(w_gc), deg=True), 360.0) - 180.0
            assert rb["phase_margin_deg"] == pytest.approx(phase, rel=RTOL_MARGIN), label
            dm = min(np.deg2rad(x) / w if x > 0 else 0.0 for x, w in zip(pm, wgc))
            assert rb["delay_margin"] == pytest.approx(dm, rel=RTOL_PEER), label
        else:
            assert rb["phase_margin_deg"] is None, label  # infinite: JSON null
        # Gain margin: the smallest crossing above 1 (increase), and the largest below 1.
        up = gm[(gm > 1.0) & np.isfinite(gm)]
        if len(up):
            assert rb["gain_margin"] == pytest.approx(float(np.min(up)), rel=RTOL_PEER), label
            lx = at(rb["phase_crossover_frequency"])
            assert abs(lx.imag) < RTOL_MARGIN * abs(lx) and lx.real < 0, label
            assert rb["gain_margin"] == pytest.approx(1.0 / abs(lx), rel=RTOL_MARGIN), label
        else:
            assert rb["gain_margin"] is None, label
        down = gm[gm < 1.0]
        if len(down):
            assert rb["gain_reduction_margin"] == pytest.approx(float(np.max(down)), rel=RTOL_PEER), label
        # Closed-loop poles: numpy's roots of A R + q^-nk B S.
        r_prime, s, _ = controller(p)
        a, bd = plant(case)
        closed = trim(padded_sum(np.convolve(np.convolve(a, [1.0, -1.0]), r_prime), np.convolve(bd, s)))
        want = np.sort_complex(np.roots(closed))
        got = np.sort_complex(np.array([x["re"] + 1j * x["im"] for x in rb["closed_loop_poles"]]))
        assert len(got) == len(want), label
        # Double poles are conditioned like sqrt(eps): compare the moduli loosely, the
        # polynomial (above) tightly.
        np.testing.assert_allclose(np.abs(got), np.abs(want), rtol=0, atol=1e-6, err_msg=label)
        assert rb["stable"] == bool(np.all(np.abs(want) < 1.0)), label


def fmu(version: str, model: str) -> Path:
    path = target_dir() / "fmu" / version / f"{model}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} does not exist: build the FMUs first with `cargo xtask fmu`")
    return path


def test_fmpy_runs_the_designed_controller_like_airmotor_run(tmp_path: Path) -> None:
    d = tmp_path
    (d / "medium.json").write_text(model_json([-1.774097, 0.7780964], [-7.859140e-4, 4.149995e-3], [], 1, "arx"))
    (d / "high.json").write_text(model_json([-1.886524, 0.8908014], [-2.557386e-4, 2.926874e-3], [], 1, "arx"))
    (d / "targets.toml").write_text(
        "sample_period = 0.01\n\n[medium]\nmodel = \"medium.json\"\nnatural_frequency = 5.0\n"
        "damping = 0.8\nauxiliary = [0.75, 0.75]\n\n[high]\nmodel = \"high.json\"\n"
        "rise_time = 0.6\novershoot_percent = 3.0\nauxiliary = [0.85]\nt = \"dominant\"\n"
    )
    airmotor("design", "--targets", "targets.toml", "--out", "designed.toml", cwd=d)
    params = tomllib.loads((d / "designed.toml").read_text())["parameters"]
    assert params["high_t_from_s"] is False
    servo = fmu("fmi2", "AirMotorServo")
    (d / "loop.toml").write_text(
        f"[experiment]\nstop = 9.0\nstep = 0.01\n\n[[unit]]\nname = \"servo\"\nfmu = \"{servo}\"\n"
        "parameters_file = \"designed.toml\"\nparameters_prefix = \"controller.\"\n\n"
        "[[stimulus]]\ninput = \"servo.setpoint\"\nkind = \"staircase\"\nlevels = [200.0, 450.0, 620.0]\n"
        "duration = 3.0\n\n[record]\nvariables = [\"servo.setpoint\", \"servo.speed\", "
        "\"servo.valve_command\", \"servo.region\"]\n"
    )
    airmotor("run", "loop.toml", "--out", "out", cwd=d)
    lines = (d / "out" / "results.csv").read_text().splitlines()
    names = [n.strip('"') for n in lines[0].split(",")]
    table = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    col = {n: table[:, i] for i, n in enumerate(names)}
    t = col["time"]
    signals = np.zeros(len(t), dtype=[("time", np.float64), ("setpoint", np.float64)])
    signals["time"], signals["setpoint"] = t, col["servo.setpoint"]
    start_values = {f"controller.{k}": v for k, v in params.items()}
    result = fmpy.simulate_fmu(
        str(servo), stop_time=9.0, output_interval=0.01, input=signals,
        start_values=start_values, output=["speed", "valve_command", "region"],
    )
    assert len(result) == len(t)
    for ours, theirs in [("servo.speed", "speed"), ("servo.valve_command", "valve_command"), ("servo.region", "region")]:
        np.testing.assert_allclose(
            col[ours], np.asarray(result[theirs], dtype=float), rtol=1e-9, atol=1e-9,
            err_msg=f"{ours}: airmotor run and FMPy differ",
        )
    # All three regions ran, and the designed set is not the default one.
    assert set(np.unique(col["servo.region"])) == {1.0, 2.0, 3.0}
    default = fmpy.simulate_fmu(str(servo), stop_time=9.0, output_interval=0.01, input=signals, output=["speed"])
    assert np.max(np.abs(np.asarray(default["speed"]) - col["servo.speed"])) > 1.0
