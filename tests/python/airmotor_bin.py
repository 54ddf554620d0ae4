"""Where the peer tests find the build: cargo's target directory and the runner's command line
(``$AIRMOTOR_BIN`` if set, else the newest of the debug and release builds). A missing binary
fails the test, never skips it."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def target_dir() -> Path:
    """Cargo's target directory (CARGO_TARGET_DIR is relative to the repo root, where cargo runs)."""
    target = os.environ.get("CARGO_TARGET_DIR")
    return ROOT / target if target else ROOT / "target"


def runner_binary() -> Path:
    """`airmotor`: $AIRMOTOR_BIN if set, else the newest of the debug and release builds."""
    explicit = os.environ.get("AIRMOTOR_BIN")
    if explicit:
        path = Path(explicit)
        if not path.is_file():
            pytest.fail(f"AIRMOTOR_BIN={explicit} is not a file")
        return path
    built = [target_dir() / profile / "airmotor" for profile in ("debug", "release")]
    built = [p for p in built if p.is_file()]
    if not built:
        pytest.fail(
            f"no {target_dir()}/{{debug,release}}/airmotor: build it with"
            " `cargo build -p airmotor-runner` or set AIRMOTOR_BIN"
        )
    return max(built, key=lambda p: p.stat().st_mtime)
