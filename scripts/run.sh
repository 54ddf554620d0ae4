#!/usr/bin/env bash
# The project's main job (the README's): builds and packages the six FMUs, builds the runner,
# then runs the default scenario (scenarios/closed_loop.toml: plant and controller as two
# FMUs through the set-point staircase 200 / 450 / 620 rev/min), writing out/closed_loop/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cargo xtask fmu
cargo build --release --quiet -p airmotor-runner
exec target/release/airmotor run scenarios/closed_loop.toml --out out/closed_loop "$@"
