"""The hardware adapter's benchmarks, in one session, written into BENCHMARKS.md (section
"Hardware adapter"): the real-time HIL loop over loopback against the libmodbus server
(tests/modbus/server.c) at 100 Hz for 60 s and at 1 kHz for 10 s, under SCHED_OTHER and, where
the process may, SCHED_FIFO (`--realtime`); the IO of one cycle (the FC 23 request) from the
adapter's client (`airmotor rig probe --exchange`) beside a libmodbus C client
(benches/hil/modbus_client.c) and a pymodbus client doing the same request; and the rig
emulator's answer time (`airmotor rig serve`, timed by the libmodbus client).

Usage: ``python benches/hil.py [--airmotor target/release/airmotor] [--quick] [--out BENCHMARKS.md]``
(run by benches/run.sh; needs Debian's libmodbus-dev and the .venv with pymodbus). Not a test:
nothing here passes or fails.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report import command, fmt_load, load_average, machine, write_section  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DEVICE = ROOT / "scenarios/devices/rig-emulator.toml"
HEADING = "## Hardware adapter"


def build(tmp: Path) -> tuple[Path, Path]:
    """The libmodbus server and client, built with -O2."""
    out = []
    for src, name in ((ROOT / "tests/modbus/server.c", "server"),
                      (ROOT / "benches/hil/modbus_client.c", "client")):
        exe = tmp / name
        subprocess.run(["cc", "-O2", str(src), "-I/usr/include/modbus", "-lmodbus", "-o", str(exe)],
                       check=True)
        out.append(exe)
    return out[0], out[1]


def start(cmd: list[str]) -> tuple[subprocess.Popen, int]:
    """A server whose first line ends with its port."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, cwd=ROOT)
    first = proc.stdout.readline()
    return proc, int(first.strip().replace(":", " ").split()[-1])


def stop(proc: subprocess.Popen) -> None:
    proc.terminate()
    try:
        proc.wait(5)
    except subprocess.TimeoutExpired:
        proc.kill()


def bench_device(tmp: Path) -> Path:
    """The emulator's map with a fault policy that measures instead of stopping."""
    text = DEVICE.read_text().replace("max_consecutive_misses = 10", "max_consecutive_misses = 1000000")
    text = text.replace("max_miss_percent = 10.0", "max_miss_percent = 100.0")
    path = tmp / "bench-device.toml"
    path.write_text(text)
    return path


def scenario(tmp: Path, step: float, stop_time: float) -> Path:
    """The plant alone, driven by a PRBS on the valve: one FC 23 per cycle."""
    path = tmp / f"hil_{int(round(1 / step))}hz.toml"
    path.write_text(f"""[experiment]
stop = {stop_time}
step = {step}

[[unit]]
name = "plant"
fmu = "{ROOT / 'target/fmu/fmi3/AirMotor.fmu'}"

[[stimulus]]
input = "plant.valve_command"
kind = "prbs"
levels = [900.0, 1050.0]
register = 8
clock = 10
seed = 1

[record]
variables = ["plant.valve_command", "plant.adc_speed"]
""")
    return path


def hil(airmotor: Path, server: Path, device: Path, scen: Path, realtime: bool, tmp: Path) -> dict:
    # Under SCHED_FIFO the server (the device's side) is real-time too, one priority below.
    chrt = ["chrt", "-f", "70"] if realtime else []
    proc, port = start(chrt + [str(server), "--port", "0", "--quiet", "--set", "holding", "1", "800"])
    try:
        out = tmp / f"out_{scen.stem}_{'fifo' if realtime else 'other'}"
        args = [str(airmotor), "run", str(scen), "--hardware", f"plant={device}@127.0.0.1:{port}",
                "--out", str(out)] + (["--realtime"] if realtime else [])
        t = time.monotonic()
        run = subprocess.run(args, capture_output=True, text=True, cwd=ROOT)
        wall = time.monotonic() - t
    finally:
        stop(proc)
    if not (out / "summary.json").exists():
        raise SystemExit(f"{' '.join(args)} wrote no summary (exit {run.returncode}): {run.stderr}")
    summary = json.loads((out / "summary.json").read_text())
    d = summary["hardware"][0]["details"]
    return {"exit": run.returncode, "wall_s": wall, "valid": summary["valid"], "slots": d["slots"],
            "misses": d["misses"], "skipped": d["skipped"], "lateness_us": d["lateness_us"],
            "io_time_us": d["io_time_us"], "realtime": d["realtime"], "requests": d["requests"]}


def c_client(client: Path, port: int, n: int) -> dict:
    out = subprocess.run([str(client), "127.0.0.1", str(port), str(n)], capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout)


def probe(airmotor: Path, port: int, n: int, tmp: Path) -> dict:
    path = tmp / "probe.json"
    subprocess.run([str(airmotor), "rig", "probe", f"127.0.0.1:{port}", "--device", str(DEVICE),
                    "--exchange", "--count", str(n), "--json", str(path)], check=True,
                   capture_output=True, cwd=ROOT)
    r = json.loads(path.read_text())["round_trip_us"]
    return {"median_us": r["median"], "p99_us": r["p99"], "max_us": r["max"]}


def pymodbus_client(port: int, n: int) -> dict:
    from pymodbus.client import ModbusTcpClient

    c = ModbusTcpClient("127.0.0.1", port=port)
    c.connect()
    times = []
    for i in range(n):
        t = time.perf_counter_ns()
        c.readwrite_registers(read_address=1, read_count=4, write_address=0, values=[900 + (i & 1) * 150])
        times.append((time.perf_counter_ns() - t) / 1e3)
    c.close()
    times.sort()
    return {"median_us": times[len(times) // 2], "p99_us": times[int(0.99 * len(times)) - 1], "max_us": times[-1]}


def io(airmotor: Path, server: Path, client: Path, n: int, tmp: Path) -> dict:
    proc, port = start([str(server), "--port", "0", "--quiet", "--set", "holding", "1", "800"])
    try:
        # Alternate, so drifts of the machine's load fall on all three.
        result = {"libmodbus C client": [], "airmotor (tokio-modbus)": [], "pymodbus client": []}
        for _ in range(3):
            result["libmodbus C client"].append(c_client(client, port, n))
            result["airmotor (tokio-modbus)"].append(probe(airmotor, port, n, tmp))
            result["pymodbus client"].append(pymodbus_client(port, n // 4))
    finally:
        stop(proc)
    return {k: min(v, key=lambda r: r["median_us"]) for k, v in result.items()}


def emulator(airmotor: Path, client: Path, n: int, tmp: Path) -> dict:
    proc, port = start([str(airmotor), "rig", "serve", "--fmu", "target/fmu/fmi3/AirMotor.fmu",
                        "--device", str(DEVICE), "--port", "0"])
    try:
        time.sleep(0.5)
        return {"libmodbus C client": c_client(client, port, n),
                "airmotor rig probe": probe(airmotor, port, n, tmp)}
    finally:
        stop(proc)


def section(res: dict) -> list[str]:
    m = res["machine"]
    lines = [
        HEADING,
        "",
        "`benches/hil.py` (run by `benches/run.sh`): every figure from one session, on loopback",
        "(127.0.0.1), against Debian's libmodbus 3.1.6 server (`tests/modbus/server.c`, -O2) unless",
        "said otherwise. Lateness is wake-up time minus the absolute deadline; a miss is a slot",
        "whose exchange was late past the next deadline, skipped, or had no new command. The",
        "run's fault policy was loosened so that it measures instead of stopping. Under SCHED_FIFO",
        "the link thread runs at priority 80, the master's thread at 79 and the server at 70.",
        "",
        "### Machine and session",
        "",
        f"- commit `{res['commit']}`, {res['date']}",
        f"- {m['machine']}, {m['cpus']} CPUs, {m['os']}",
        f"- load average at the start {fmt_load(m['load_average_start'])}, at the end {fmt_load(m['load_average_end'])}",
        "",
        "### HIL loop (plant PRBS, one FC 23 per cycle: write holding 0, read holding 1..4)",
        "",
        "| rate, length | scheduling | slots | misses | lateness median / p99 / max (us) | IO median / p99 (us) | goal |",
        "|---|---|---|---|---|---|---|",
    ]
    for key, r in res["hil"].items():
        rate, length, goal_misses = {"100hz": ("100 Hz", "60 s", 0), "1000hz": ("1 kHz", "10 s", None)}[key.split("_")[0]]
        lat, iot = r["lateness_us"], r["io_time_us"]
        if goal_misses == 0:
            goal = "0 misses: " + ("met" if r["misses"] == 0 else "**not met**")
        else:
            share = 100 * r["misses"] / max(r["slots"], 1)
            ok = share < 0.5 and lat["median"] < 100
            goal = f"< 0.5 % misses ({share:.2f} %), median < 100 us: " + ("met" if ok else "**not met**")
        lines.append(
            f"| {rate}, {length} | {r['realtime']['mode']} | {r['slots']} | {r['misses']} | "
            f"{lat['median']:.0f} / {lat['p99']:.0f} / {lat['max']:.0f} | {iot['median']:.0f} / {iot['p99']:.0f} | {goal} |")
    c = res["io"]["libmodbus C client"]["median_us"]
    lines += [
        "",
        f"### IO of one cycle: the same FC 23 request, back to back ({res['n']} requests, best of 3 medians)",
        "",
        "| client | median (us) | p99 (us) | max (us) | vs libmodbus |",
        "|---|---|---|---|---|",
    ]
    for name, r in res["io"].items():
        lines.append(f"| {name} | {r['median_us']:.1f} | {r['p99_us']:.1f} | {r['max_us']:.0f} | {r['median_us'] / c:.2f}x |")
    ratio = res["io"]["airmotor (tokio-modbus)"]["median_us"] / c
    lines += [
        "",
        f"Goal: the adapter within 1.5x of libmodbus: {ratio:.2f}x, " + ("met." if ratio <= 1.5 else "**not met**."),
        "In the paced loop above each cycle's IO is slower than back to back: both ends wake from",
        "sleep every period (cold caches, the server's thread scheduled anew).",
        "",
        f"### The rig emulator's answer time (`airmotor rig serve`, FC 23, {res['n']} requests)",
        "",
        "| client | median (us) | p99 (us) | max (us) |",
        "|---|---|---|---|",
    ]
    for name, r in res["emulator"].items():
        lines.append(f"| {name} | {r['median_us']:.1f} | {r['p99_us']:.1f} | {r['max_us']:.0f} |")
    med = res["emulator"]["libmodbus C client"]["median_us"]
    lines += ["", f"Goal: 50 us median: {med:.1f} us, " + ("met." if med <= 50 else "**not met**."), ""]
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--airmotor", type=Path, default=ROOT / "target/release/airmotor")
    ap.add_argument("--quick", action="store_true", help="short runs, to try the script")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--out", type=Path, default=ROOT / "BENCHMARKS.md")
    a = ap.parse_args()
    load = load_average()
    res = {"commit": command("git", "rev-parse", "--short", "HEAD"),
           "date": dt.datetime.now().strftime("%Y-%m-%d %H:%M"), "hil": {}}
    n = 2000 if a.quick else 20000
    res["n"] = n
    with tempfile.TemporaryDirectory() as t:
        tmp = Path(t)
        server, client = build(tmp)
        device = bench_device(tmp)
        for rate, step, length in (("100hz", 0.01, 60.0), ("1000hz", 0.001, 10.0)):
            scen = scenario(tmp, step, 3.0 if a.quick else length)
            for realtime in (False, True):
                key = f"{rate}_{'fifo' if realtime else 'other'}"
                res["hil"][key] = hil(a.airmotor, server, device, scen, realtime, tmp)
                print(key, json.dumps(res["hil"][key]), flush=True)
        res["io"] = io(a.airmotor, server, client, n, tmp)
        print("io", json.dumps(res["io"]), flush=True)
        res["emulator"] = emulator(a.airmotor, client, n, tmp)
        print("emulator", json.dumps(res["emulator"]), flush=True)
    res["machine"] = machine(load)
    if a.json:
        a.json.write_text(json.dumps(res, indent=1))
    write_section(a.out, section(res), HEADING)


if __name__ == "__main__":
    os.chdir(ROOT)
    main()
