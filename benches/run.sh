#!/usr/bin/env bash
# Runs every benchmark in one session and writes BENCHMARKS.md: the FMUs are rebuilt, criterion
# runs fmu/benches/do_step.rs and runner/benches/master.rs (short runs: the machine is small and
# shared), FMPy runs the same experiments (benches/fmpy_prbs.py, benches/fmpy_runner.py), the
# command-line start-up of airmotor and fmpy is timed (benches/startup.py, with hyperfine if it
# is installed), and benches/report.py writes the figures with the machine. Then the linear
# identification and validation part: criterion runs sysid/benches/identify.rs and validate.rs,
# benches/peers_identify.py and peers_validate.py time numpy on the same jobs, and
# benches/report_identify.py appends its section. Then the nonlinear identification part: criterion runs sysid/benches/narx_ols.rs, narx_anfis.rs and
# narx_grnn_mlp.rs, benches/peers_narx.py times the Python peers (SysIdentPy, anfis-toolbox,
# numpy, scikit-learn) on the same data, and benches/report_narx.py appends its section. Then
# benches/csv_identify.py times the whole `airmotor identify` command on a generated 1e6-row CSV
# next to pandas + numpy and writes its section. Last, the
# control design: criterion runs design/benches/design.rs, benches/peers_design.py times numpy and
# python-control on the same designs, and benches/report_design.py writes its section.
# Then benches/hil.py times the hardware adapter (the real-time loop against the libmodbus
# server, the FC 23 request beside libmodbus and pymodbus clients, the rig emulator's answers)
# and writes its section. Needs .venv (created by scripts/test.sh) and Debian's libmodbus-dev.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if [[ ! -x .venv/bin/python ]]; then
    echo "error: .venv is missing: run scripts/test.sh once first" >&2
    exit 1
fi
TARGET=${CARGO_TARGET_DIR:-target}
SINCE=$(date +%s)
mkdir -p "$TARGET/bench"

cargo xtask fmu
cargo bench -p airmotor-fmu --bench do_step -- --warm-up-time 1 --measurement-time 3
# Also packages the Trivial C FMU (under $TARGET/release/build/airmotor-tests-*/) for FMPy.
cargo bench -p airmotor-runner --bench master -- --warm-up-time 1 --measurement-time 3
cargo build --release -p airmotor-runner
.venv/bin/python benches/fmpy_prbs.py --json "$TARGET/bench/fmpy_prbs.json"
.venv/bin/python benches/fmpy_runner.py --json "$TARGET/bench/fmpy_runner.json"
AIRMOTOR_BIN="$TARGET/release/airmotor" .venv/bin/python benches/startup.py --json "$TARGET/bench/startup.json"
.venv/bin/python benches/report.py --fmpy "$TARGET/bench/fmpy_prbs.json" \
    --runner-fmpy "$TARGET/bench/fmpy_runner.json" --startup "$TARGET/bench/startup.json" \
    --criterion "$TARGET/criterion" --since "$SINCE"
IDENTIFY_LOAD=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || true)
for bench in identify validate; do
    cargo bench -p airmotor-sysid --bench "$bench" -- --warm-up-time 1 --measurement-time 3
done
.venv/bin/python benches/peers_identify.py --json "$TARGET/bench/peers_identify.json"
.venv/bin/python benches/peers_validate.py --json "$TARGET/bench/peers_validate.json"
.venv/bin/python benches/report_identify.py --peers-identify "$TARGET/bench/peers_identify.json" \
    --peers-validate "$TARGET/bench/peers_validate.json" --criterion "$TARGET/criterion" \
    --since "$SINCE" --criterion-load "$IDENTIFY_LOAD"
NARX_LOAD=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || true)
for bench in narx_ols narx_anfis narx_grnn_mlp; do
    cargo bench -p airmotor-sysid --bench "$bench" -- --warm-up-time 1 --measurement-time 3
done
.venv/bin/python benches/peers_narx.py --json "$TARGET/bench/peers_narx.json"
.venv/bin/python benches/report_narx.py --peers "$TARGET/bench/peers_narx.json" \
    --criterion "$TARGET/criterion" --since "$SINCE" --criterion-load "$NARX_LOAD"
.venv/bin/python benches/csv_identify.py --bin "this build=$TARGET/release/airmotor" \
    --section BENCHMARKS.md
DESIGN_LOAD=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || true)
cargo bench -p airmotor-design --bench design -- --warm-up-time 1 --measurement-time 3
.venv/bin/python benches/peers_design.py --json "$TARGET/bench/peers_design.json"
.venv/bin/python benches/report_design.py --peers "$TARGET/bench/peers_design.json" \
    --criterion "$TARGET/criterion" --since "$SINCE" --criterion-load "$DESIGN_LOAD"
.venv/bin/python benches/hil.py --airmotor "$TARGET/release/airmotor" --json "$TARGET/bench/hil.json"
