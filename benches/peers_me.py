"""FMPy side of the model-exchange benchmarks (runner/benches/me.rs): BouncingBall and
VanDerPol (FMI 3, tests/c_fmus) over their default experiments through
``fmpy.simulate_fmu(..., fmi_type="ModelExchange")``: CVode at relative tolerance 1e-6 (as the
runner's adaptive solvers), and Euler with a 1 ms step and outputs every 1 ms (FMPy's Euler
steps once per output interval), each followed by ``write_csv`` as the runner writes its CSV.

Each figure is the median of several timed runs after one warm-up run; the archive is
extracted by each call, as the runner's ``simulate`` unzips it.
Usage: ``.venv/bin/python benches/peers_me.py [--runs N] [--json OUT]`` after the Rust
tests or benchmarks packaged the C test FMUs.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import fmpy
from fmpy.util import write_csv

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from airmotor_bin import target_dir  # noqa: E402

CASES = {
    "me_bouncing_ball": "fmi3/BouncingBall",
    "me_van_der_pol": "fmi3/VanDerPol",
}


def c_fmu(name: str) -> Path:
    found = sorted(target_dir().glob(f"*/build/airmotor-tests-*/out/fixtures/valid/{name}.fmu"), key=lambda p: p.stat().st_mtime)
    if not found:
        raise SystemExit(f"no packaged {name}.fmu: run the Rust tests or benchmarks first")
    return found[-1]


def median_time(job, runs: int) -> float:
    job()
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        job()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    results = {}
    out = Path(tempfile.mkdtemp()) / "out.csv"
    for group, name in CASES.items():
        path = str(c_fmu(name))

        def cvode():
            r = fmpy.simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-6)
            write_csv(out, r)

        def euler():
            r = fmpy.simulate_fmu(path, fmi_type="ModelExchange", solver="Euler", step_size=1e-3, output_interval=1e-3, record_events=False)
            write_csv(out, r)

        results[f"{group}/cvode"] = median_time(cvode, args.runs)
        results[f"{group}/euler_1e-3"] = median_time(euler, max(3, args.runs // 2))
        print(group, {k: v for k, v in results.items() if k.startswith(group)})
    record = {"fmpy": fmpy.__version__, "python": sys.version.split()[0], "runs": args.runs, "results": results}
    if args.json:
        args.json.write_text(json.dumps(record, indent=2))
    else:
        print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
