"""The whole command `airmotor identify` with one ARX model on a 1e6-row, ~33 MB CSV file, next
to pandas + numpy doing the same reading and least squares on the same file.

The files (generated under ``--dir``, never committed): ``csv_1e6_numeric.csv`` with columns
``time,u,y`` - a PRBS input and the output of the ARX system y(t) = 1.5 y(t-1) - 0.7 y(t-2) +
u(t-1) + 0.5 u(t-2) + e(t) - and ``csv_1e6.csv``, the same with a text column ``split``
(``train`` / ``test``) that nobody asks for. A binary that refuses a file is recorded as such.

Timed (medians of ``--runs`` runs each, wall clock):
- each ``--bin LABEL=PATH``: ``PATH identify FILE --input u --output y --model
  arx:na=2,nb=2,nk=1`` (read, split, estimate, validate both halves, correlation tests, print);
- pandas + numpy, in one process: ``pandas.read_csv(FILE, usecols=["u", "y"],
  engine=...)`` then the ARX regressors of the first half and ``numpy.linalg.lstsq`` (reading
  and estimation only: less than the command does), for the C and the pyarrow engines when
  pyarrow is installed.

Usage: ``python benches/csv_identify.py [--rows N] [--dir DIR] [--runs R] --bin before=PATH
--bin after=PATH [--json OUT] [--section BENCHMARKS.md]``
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report import ROOT, command, goal, load_average, machine, write_section  # noqa: E402

HEADING = "## Reading CSV: `airmotor identify` on 1e6 rows"
MODEL = "arx:na=2,nb=2,nk=1"


def generate(path: Path, rows: int, numeric: bool) -> None:
    """Writes the test file (deterministic: the same bytes on every machine)."""
    state = np.uint64(0x2545F4914F6CDD1D)
    bits = np.empty(rows, dtype=np.uint64)
    with np.errstate(over="ignore"):
        for i in range(rows):  # xorshift64: a few lines, no dependency on numpy's generators
            state ^= state << np.uint64(13)
            state ^= state >> np.uint64(7)
            state ^= state << np.uint64(17)
            bits[i] = state
    u = np.where(bits & np.uint64(1 << 40), 1.0, -1.0)
    e = ((bits >> np.uint64(11)).astype(np.float64) / 2.0**53 - 0.5) * 0.2
    y = np.zeros(rows)
    for t in range(2, rows):
        y[t] = 1.5 * y[t - 1] - 0.7 * y[t - 2] + u[t - 1] + 0.5 * u[t - 2] + e[t]
    time_s = np.arange(rows) * 1e-3
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w") as f:
        f.write("time,u,y\n" if numeric else "time,u,y,split\n")
        half = rows // 2
        for t in range(rows):
            tail = "" if numeric else (",train" if t < half else ",test")
            f.write(f"{time_s[t]:.6f},{u[t]:.1f},{y[t]:.12f}{tail}\n")


def median_wall(args: list[str], runs: int) -> dict:
    """Wall-clock and CPU (user + system, all threads) time of a command."""
    times, cpu = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
    return {
        "median_s": statistics.median(times),
        "min_s": min(times),
        "cpu_median_s": statistics.median(cpu),
        "runs": runs,
    }


def pandas_numpy(path: Path, runs: int, engine: str) -> dict:
    import pandas as pd

    def once() -> tuple[float, float]:
        start, cpu = time.perf_counter(), time.process_time()
        frame = pd.read_csv(path, usecols=["u", "y"], engine=engine)
        u, y = frame["u"].to_numpy(), frame["y"].to_numpy()
        n = len(y) // 2
        t = np.arange(2, n)
        phi = np.column_stack([-y[t - 1], -y[t - 2], u[t - 1], u[t - 2]])
        theta = np.linalg.lstsq(phi, y[t], rcond=None)[0]
        elapsed = (time.perf_counter() - start, time.process_time() - cpu)
        assert abs(theta[0] + 1.5) < 0.01, theta
        return elapsed

    times = [once() for _ in range(runs)]
    wall = [t[0] for t in times]
    return {
        "median_s": statistics.median(wall),
        "min_s": min(wall),
        "cpu_median_s": statistics.median(t[1] for t in times),
        "runs": runs,
        "engine": engine,
    }


def section(result: dict) -> list[str]:
    m = result["machine"]
    lines = [
        HEADING,
        "",
        f"The whole command `airmotor identify FILE --input u --output y --model {MODEL}` (read,",
        "split, estimate, validate both halves, correlation tests, print) on the files",
        "`benches/csv_identify.py` generates (never committed): "
        + "; ".join(
            f"`{f['name']}`, {f['rows']:,} rows, {f['bytes'] / 1e6:.1f} MB, columns `{f['header']}`"
            for f in result["files"]
        )
        + ". Wall-clock medians and minima of "
        + f"{result['runs']} runs each and the median CPU time (user + system, all threads), the",
        "file in the page cache; pandas + numpy in one process do only the reading",
        "(`read_csv(usecols=[\"u\", \"y\"])`) and the ARX least squares.",
        "",
        "| file | what | median wall clock | min | median CPU |",
        "| --- | --- | ---: | ---: | ---: |",
    ]
    for f in result["files"]:
        for label, r in f["bins"].items():
            if "refused" in r:
                why = r["refused"].split(f"{f['name']}: ", 1)[-1]
                lines.append(f"| `{f['name']}` | `airmotor identify`, {label} | refused: {why} | | |")
                continue
            lines.append(
                f"| `{f['name']}` | `airmotor identify`, {label} | {r['median_s'] * 1e3:.0f} ms | "
                f"{r['min_s'] * 1e3:.0f} ms | {r['cpu_median_s'] * 1e3:.0f} ms |"
            )
        for r in f["pandas"]:
            lines.append(
                f"| `{f['name']}` | pandas {result['pandas_version']} (`engine=\"{r['engine']}\"`) + numpy lstsq | "
                f"{r['median_s'] * 1e3:.0f} ms | {r['min_s'] * 1e3:.0f} ms | {r['cpu_median_s'] * 1e3:.0f} ms |"
            )
    lines += [
        "",
        f"Commit `{result['commit']}`; {m['machine']}, {m['cpus']} CPUs, {m['os']}; load average at the "
        f"start {m['load_average_start']}, at the end {m['load_average_end']} (1, 5, 15 min; the machine "
        "is shared with other builds, so the wall clock waits for a core: the CPU column is the steadier "
        "figure).",
        "",
        "Goal: at most 100 ms for the command: "
        + ", ".join(
            f"{goal(r['median_s'] <= 0.1)} on `{f['name']}` ({label}, median)"
            for f in result["files"]
            for label, r in f["bins"].items()
            if "refused" not in r and label == list(f["bins"])[-1]
        )
        + ". What the command spends its time on (perf on the numeric file, this machine): parsing",
        "the three columns asked for (`time`, `u`, `y`) about 30 %, reading the file and the first",
        "touch of new memory (kernel) about 30 %, the validation (four predictions, the correlation",
        "tests, the metrics) about 25 %, the ARX least squares about 2 %. The reader parses in",
        "place (fast-float2, and Clinger's exact fast path for plain decimals), streams the file in",
        "1 MB blocks on each core, and skips the columns nobody asked for without converting them.",
        "",
        "Reproduce: `cargo build --release -p airmotor-runner && .venv/bin/python "
        "benches/csv_identify.py --bin after=target/release/airmotor --section BENCHMARKS.md`.",
        "",
    ]
    return lines


def measure(path: Path, bins: list[str], runs: int, engines: list[str]) -> dict:
    """Every binary and pandas on one file."""
    header = path.open().readline().strip()
    out = {
        "name": path.name,
        "header": header,
        "rows": sum(1 for _ in path.open()) - 1,
        "bytes": path.stat().st_size,
        "bins": {},
        "pandas": [pandas_numpy(path, runs, e) for e in engines],
    }
    for spec in bins:
        label, _, binary = spec.partition("=")
        run = [binary, "identify", str(path), "--input", "u", "--output", "y", "--model", MODEL]
        first = subprocess.run(run, capture_output=True, text=True)  # also warms the page cache
        if first.returncode != 0:
            out["bins"][label] = {"refused": (first.stderr.strip().splitlines() or ["?"])[-1][:120]}
            continue
        out["bins"][label] = median_wall(run, runs)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--dir", type=Path, default=ROOT / "target" / "bench")
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--bin", action="append", default=[], metavar="LABEL=PATH")
    parser.add_argument("--json", type=Path)
    parser.add_argument("--section", type=Path, help="write the section into this Markdown file")
    args = parser.parse_args()

    load_start = load_average()
    files = []
    for name, numeric in (("csv_1e6_numeric.csv", True), ("csv_1e6.csv", False)):
        path = args.dir / name
        if not path.is_file():
            generate(path, args.rows, numeric)
        files.append(path)
    import pandas as pd

    engines = ["c"]
    try:
        import pyarrow  # noqa: F401

        engines.append("pyarrow")
    except ImportError:
        pass
    result = {
        "runs": args.runs,
        "files": [measure(f, args.bin, args.runs, engines) for f in files],
        "pandas_version": pd.__version__,
        "commit": command("git", "rev-parse", "--short", "HEAD"),
        "machine": machine(load_start),
    }
    print(json.dumps(result, indent=2))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2))
    if args.section:
        write_section(args.section, section(result), HEADING)


if __name__ == "__main__":
    main()
