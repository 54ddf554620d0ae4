#!/usr/bin/env bash
# The project's main job (the README's): builds and packages the FMUs, then runs the closed
# loop (AirMotorServo, FMI 3) through the set-point staircase 200 / 450 / 620 rev/min and
# writes out/servo.csv.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
exec cargo xtask run "$@"
