#!/usr/bin/env bash
# The project's test command (the README's): formatting, the ten packaged FMUs, the committed
# modelDescription files, every Rust test (including the end-to-end tests that load the
# packaged FMUs and the hardware adapter's tests against libmodbus and mbpoll), clippy, and the
# Python peers (tests/python: FMPy, pymodbus, ...) in a pinned virtualenv at .venv.
# Needs only the Rust toolchain, a C compiler and Python 3.11 with pip; pip reaches PyPI the
# first time and whenever tests/python/requirements.txt changes, and apt-get installs Debian's
# libmodbus-dev and mbpoll when they are missing.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

step() { printf '\n==> %s\n' "$*"; }

# --- Debian packages the hardware tests need ------------------------------------------------------
# libmodbus-dev: the C Modbus server the adapter is tested against (tests/modbus/server.c);
# mbpoll: a third-party Modbus client run against `airmotor rig serve`.
MISSING=()
[[ -f /usr/include/modbus/modbus.h ]] || MISSING+=(libmodbus-dev)
command -v mbpoll >/dev/null || MISSING+=(mbpoll)
if (( ${#MISSING[@]} )); then
    step "installing ${MISSING[*]} (apt-get)"
    SUDO=$([[ $(id -u) -eq 0 ]] || echo sudo)
    $SUDO apt-get update -qq >/dev/null
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${MISSING[@]}" >/dev/null
fi

# --- Python virtualenv from the pinned requirements -------------------------------------------
REQUIREMENTS=tests/python/requirements.txt
VENV=.venv
STAMP="$VENV/.requirements.sha256"
PYTHON_HOST=$(command -v python3.11 || command -v python3 || true)
if [[ -z "$PYTHON_HOST" ]]; then
    echo "error: python3.11 (or python3) is needed for the FMPy tests" >&2
    exit 1
fi
if [[ ! -x "$VENV/bin/python" ]]; then
    step "creating $VENV with $("$PYTHON_HOST" --version 2>&1)"
    rm -rf "$VENV"
    if ! "$PYTHON_HOST" -m venv "$VENV"; then
        # Debian-style Pythons may lack ensurepip: make the venv bare, then install pip into
        # it with the host's pip.
        rm -rf "$VENV"
        "$PYTHON_HOST" -m venv --without-pip "$VENV"
        "$PYTHON_HOST" -m pip --python "$VENV/bin/python" install --quiet pip
    fi
fi
WANT=$(sha256sum "$REQUIREMENTS" | cut -d' ' -f1)
if [[ "$(cat "$STAMP" 2>/dev/null || true)" != "$WANT" ]]; then
    step "installing $REQUIREMENTS into $VENV"
    "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r "$REQUIREMENTS"
    echo "$WANT" > "$STAMP"
fi

# --- Rust --------------------------------------------------------------------------------------
step "cargo fmt --all -- --check"
cargo fmt --all -- --check

# The check comes before `cargo xtask fmu`, which rewrites the XML: after it the check could
# not fail.
step "cargo xtask xml --check"
cargo xtask xml --check

step "cargo xtask fmu"
cargo xtask fmu

step "cargo test --workspace --all-targets"
cargo test --workspace --all-targets

# --all-targets leaves out documentation tests: the libraries' examples run here.
step "cargo test --doc -p airmotor-sysid -p airmotor-rng"
cargo test --doc -p airmotor-sysid -p airmotor-rng

step "cargo clippy --workspace --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

# --- FMPy gate -----------------------------------------------------------------------------------
step "pytest tests/python"
"$VENV/bin/python" -m pytest -q tests/python
