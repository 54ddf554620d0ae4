#!/usr/bin/env bash
# Peak memory (maximum resident set size, /usr/bin/time -v) of long `airmotor run`s and of
# `airmotor simulate`, for 1e6 and 1e7 communication steps, and writes the section
# "Memory of long runs" of BENCHMARKS.md (only that section: it replaces it, or appends it).
#
#   bash benches/memory.sh [--before OLD_AIRMOTOR] [--steps "1e6 1e7"] [--no-write]
#
# --before runs the same scenarios with another build of airmotor (e.g. one built from an
# earlier commit) for a before/after table. Needs target/fmu (cargo xtask fmu) and a release
# build (cargo build --release -p airmotor-runner), GNU time (/usr/bin/time) and python3.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

TARGET=${CARGO_TARGET_DIR:-target}
AFTER="$TARGET/release/airmotor"
BEFORE=""
STEPS="1e6 1e7"
WRITE=1
while [[ $# -gt 0 ]]; do
    case "$1" in
        --before) BEFORE="$2"; shift 2 ;;
        --steps) STEPS="$2"; shift 2 ;;
        --no-write) WRITE=0; shift ;;
        *) echo "error: unknown argument $1" >&2; exit 2 ;;
    esac
done
for tool in /usr/bin/time python3; do
    command -v "$tool" > /dev/null || { echo "error: $tool is needed" >&2; exit 2; }
done
[[ -x "$AFTER" ]] || { echo "error: $AFTER is missing: cargo build --release -p airmotor-runner" >&2; exit 2; }
FMU="$PWD/$TARGET/fmu/fmi3/AirMotor.fmu"
[[ -f "$FMU" ]] || { echo "error: $FMU is missing: cargo xtask fmu" >&2; exit 2; }

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

# One scenario per kind of run: the plant at a 1 ms step under a PRBS, the command and every
# output recorded (7 columns and time).
#   record:    no analysis
#   criterion: a settling-time criterion on the speed over the last 10 s
#   identify:  ARX(2,2,1) on the last 100 s of valve command and ADC speed
scenario() {
    local kind=$1 steps=$2
    local stop
    stop=$(python3 -c "print(repr(float($steps) * 1e-3))")
    cat <<EOF
[experiment]
stop = $stop
step = 0.001

[[unit]]
name = "plant"
fmu = "$FMU"

[[stimulus]]
input = "plant.valve_command"
kind = "prbs"
levels = [900.0, 1050.0]
register = 16
clock = 100
seed = 1

[record]
variables = ["plant.valve_command", "plant.speed", "plant.adc_speed", "plant.f2v_voltage", "plant.chamber_pressure", "plant.valve_pressure", "plant.motor_torque"]
EOF
    case "$kind" in
        criterion) cat <<EOF

[[criteria]]
signal = "plant.speed"
metric = "settling_time"
target = 465.0
band = 0.5
from = $(python3 -c "print(repr($stop - 10.0))")
op = ">="
bound = 0.0
EOF
            ;;
        identify) cat <<EOF

[[identify]]
name = "m"
input = "plant.valve_command"
output = "plant.adc_speed"
from = $(python3 -c "print(repr($stop - 100.0))")
remove_offset = true
models = ["arx:na=2,nb=2,nk=1"]
EOF
            ;;
    esac
}

REPEATS=${REPEATS:-3}

# Runs "$@" under GNU time $REPEATS times; prints "peak_kib median_seconds status" (the
# largest peak, the median wall time, the last exit status).
measure() {
    local log="$WORK/time.log"
    : > "$WORK/times"
    for _ in $(seq "$REPEATS"); do
        /usr/bin/time -v "$@" > /dev/null 2> "$log" || true
        cat "$log" >> "$WORK/times"
    done
    python3 - "$WORK/times" <<'EOF'
import re, statistics, sys
text = open(sys.argv[1]).read()
rss = [int(m) for m in re.findall(r"Maximum resident set size \(kbytes\): (\d+)", text)]
wall = re.findall(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", text)
status = re.findall(r"Exit status: (\d+)", text)
if not rss or not wall:
    sys.exit("no GNU time output: " + text[-300:])
def seconds(w):
    parts = [float(p) for p in w.split(":")]
    return sum(p * 60 ** i for i, p in enumerate(reversed(parts)))
print(max(rss), f"{statistics.median(seconds(w) for w in wall):.1f}", status[-1] if status else "?")
EOF
}

RESULTS="$WORK/results.tsv"
: > "$RESULTS"
for steps in $STEPS; do
    for kind in record criterion identify; do
        scenario "$kind" "$steps" > "$WORK/$kind.toml"
        for which in after before; do
            bin=$AFTER
            [[ $which == before ]] && bin=$BEFORE
            [[ -z "$bin" ]] && continue
            read -r kib secs status < <(measure "$bin" run "$WORK/$kind.toml" --out "$WORK/out-$which")
            bytes=$(stat -c %s "$WORK/out-$which/results.csv" 2>/dev/null || echo 0)
            printf 'run\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$kind" "$steps" "$which" "$kib" "$secs" "$status" "$bytes" >> "$RESULTS"
            echo "run $kind $steps $which: $kib KiB, $secs s, status $status" >&2
            rm -rf "$WORK/out-$which"
        done
    done
    stop=$(python3 -c "print(repr(float($steps) * 1e-3))")
    read -r kib secs status < <(measure "$AFTER" simulate "$FMU" --stop-time "$stop" --step-size 0.001 --start-value valve_command=1000 --output-file "$WORK/sim.csv")
    bytes=$(stat -c %s "$WORK/sim.csv" 2>/dev/null || echo 0)
    printf 'simulate\t-\t%s\tafter\t%s\t%s\t%s\t%s\n' "$steps" "$kib" "$secs" "$status" "$bytes" >> "$RESULTS"
    echo "simulate $steps: $kib KiB, $secs s, status $status" >&2
    rm -f "$WORK/sim.csv"
done

COMMIT=$(git rev-parse --short HEAD)
git diff --quiet HEAD -- . 2>/dev/null || COMMIT="$COMMIT (with uncommitted changes)"
REPEATS=$REPEATS python3 - "$RESULTS" "$COMMIT" "$BEFORE" "$STEPS" "$WRITE" <<'EOF'
import os, platform, re, subprocess, sys, time
from pathlib import Path

results, commit, before, steps, write = sys.argv[1:6]
rows = [line.split("\t") for line in Path(results).read_text().splitlines() if line]
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
mib = lambda kib: f"{int(kib) / 1024:.0f}"
gb = lambda b: f"{int(b) / 1e9:.2f}"
lines = [
    "## Memory of long runs (peak RSS)",
    "",
    "Peak resident memory of `airmotor run` and `airmotor simulate` (GNU time's maximum resident",
    "set size) on the AirMotor FMU at a 1 ms step under a PRBS, the command and every output",
    "recorded (7 columns and time). `record`: no analysis; `criterion`: a settling-time criterion",
    "on the speed over the last 10 s; `identify`: ARX(2,2,1) on the last 100 s. `simulate`: the",
    "same FMU at a constant command (`--start-value valve_command=1000`), every output recorded.",
    "The run streams its rows to the CSV and keeps in memory only the columns the analysis names",
    "over the windows it reads, so memory stays flat in the run length; an analysis window of N",
    "rows costs 8 bytes per kept column per row (plus the identification's own work).",
    "",
    f"- written by `bash benches/memory.sh{' --before OLD' if before else ''} --steps \"{steps}\"` on {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; each figure from {os.environ.get('REPEATS', '3')} runs: the largest peak RSS, the median wall time",
    f"- code: {commit}" + ("; before: the same scenarios with `airmotor` built from the commit before the streaming change (116b283)" if before else ""),
    f"- CPU: {cpu}, nproc = {os.cpu_count()} (shared machine); {platform.system()} {platform.release()}",
    "",
]
if before:
    lines += ["| command | analysis | steps | peak RSS before, MiB | peak RSS after, MiB | wall before, s | wall after, s | CSV, GB |",
              "|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        if r[3] != "after":
            continue
        old = next((o for o in rows if o[:3] == r[:3] and o[3] == "before"), None)
        lines.append(f"| {r[0]} | {r[1]} | {float(r[2]):.0e} | {mib(old[4]) if old else '-'} | {mib(r[4])} | {old[5] if old else '-'} | {r[5]} | {gb(r[7])} |")
else:
    lines += ["| command | analysis | steps | peak RSS, MiB | wall, s | CSV, GB |", "|---|---|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r[0]} | {r[1]} | {float(r[2]):.0e} | {mib(r[4])} | {r[5]} | {gb(r[7])} |")
failed = [r for r in rows if r[6] not in ("0", "1")]
if failed:
    lines += ["", "Runs that did not finish: " + ", ".join(f"{r[0]} {r[1]} {r[2]} {r[3]} (status {r[6]})" for r in failed)]
section = "\n".join(lines) + "\n"
print(section)
if write == "1":
    path = Path("BENCHMARKS.md")
    text = path.read_text()
    heading = lines[0]
    start = text.find(heading)
    if start < 0:
        text = text.rstrip("\n") + "\n\n" + section
    else:
        end = text.find("\n## ", start + len(heading))
        text = text[:start] + section + (text[end + 1:] if end >= 0 else "")
    path.write_text(text)
EOF
