"""CSV as users have it: the runner's one CSV reader against pandas on the same awkward file.

The file (generated here, seeded): a UTF-8 byte-order mark, CRLF line ends, quoted header names
with spaces, brackets and a comma, blank lines, a text column nobody asks for (``split`` with
``train`` / ``test``), a quoted free-text column with commas, doubled quotes and a line break
inside, and numbers written every way a tool writes them (integers, ``+2``, ``1.0``, exponents,
17 significant digits, quoted numbers, spaces around a number).

What the runner parsed is made visible through the command line: ``airmotor predict`` with a
model that copies its input (ARX with ``na = 0``, ``nb = 1``, ``nk = 0``, ``b1 = 1``: the
free-run prediction is the input itself) writes the measured output and the prediction, i.e.
the parsed input, row by row. Both columns must equal ``pandas.read_csv(usecols=...)``'s bit for
bit (both parsers round correctly; the runner writes the shortest representation that reads
back exactly).

And what pandas accepts but the runner refuses, by design, with the line at fault (exit 2):
a row with more fields than the header (pandas with ``usecols`` silently drops the extra one),
and time that goes back (``identify``).
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
from airmotor_bin import runner_binary

SEED = 20261216
ROWS = 400
U, Y = "input u [counts]", "speed, rpm"


def awkward_file(path: Path) -> None:
    rng = np.random.default_rng(SEED)
    lines = [f'\ufefftime,"{U}","{Y}",split,"note, free text"']
    for k in range(ROWS):
        u = int(rng.integers(-3, 4))
        y = float(rng.normal(0, 100))
        u_text = [f"{u}", f"{u}.0", f"+{u}" if u >= 0 else f"{u}", f'"{u}"', f"  {u} "][k % 5]
        y_text = [repr(y), f"{y:.17g}", f"{y:.6e}", f'"{y!r}"', f" {y:.3f}"][(k // 5) % 5]
        split = "train" if k < ROWS // 2 else "test"
        note = ['plain', '"a, b"', '"say ""hi"""', '"two\nlines"', ""][k % 5]
        lines.append(f"{k * 0.001:.3f},{u_text},{y_text},{split},{note}")
        if k % 97 == 0:
            lines.append("")
    path.write_bytes(("\r\n".join(lines) + "\r\n").encode())


def copy_input_model(path: Path) -> None:
    """An ARX model whose free run is its input: y(t) = 1 * u(t)."""
    identity = {"offset": 0.0, "scale": 1.0}
    model = {
        "kind": "arx",
        "orders": {"na": 0, "nb": 1, "nc": 0, "nf": 0, "nk": 0},
        "a": [],
        "b": [1.0],
        "c": [],
        "f": [],
        "covariance": None,
        "noise_variance": 0.0,
        "input_scaling": identity,
        "output_scaling": identity,
        "convention": "A(q) y(t) = B(q)/F(q) u(t-nk) + C(q) e(t)",
    }
    path.write_text(json.dumps(model))


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(runner_binary()), *args], capture_output=True, text=True)


def test_the_runner_parses_the_awkward_file_as_pandas_does(tmp_path: Path) -> None:
    data, model, out = tmp_path / "rig.csv", tmp_path / "copy.json", tmp_path / "parsed.csv"
    awkward_file(data)
    copy_input_model(model)
    done = run("predict", str(model), str(data), "--input", U, "--output", Y, "--mode", "free-run",
               "--output-file", str(out))
    assert done.returncode == 0, done.stderr
    ours = pd.read_csv(out)
    theirs = pd.read_csv(data, usecols=[U, Y])
    assert len(theirs) == ROWS and len(ours) == ROWS
    assert theirs[U].dtype.kind in "if" and theirs[Y].dtype.kind == "f"
    np.testing.assert_array_equal(ours["measured"].to_numpy(), theirs[Y].to_numpy(dtype=float))
    np.testing.assert_array_equal(ours["predicted"].to_numpy(), theirs[U].to_numpy(dtype=float))
    # identify reads the same file (text columns and all) and runs.
    done = run("identify", str(data), "--input", U, "--output", Y, "--model", "arx:na=1,nb=1,nk=1")
    assert done.returncode == 0, done.stderr


def test_ragged_rows_and_time_going_back_are_refused_with_their_line(tmp_path: Path) -> None:
    data = tmp_path / "rig.csv"
    awkward_file(data)
    text = data.read_bytes().decode()
    lines = text.split("\r\n")
    # The physical line of the row at time 0.150 (0-based lines; a note may span two).
    at = next(i for i, line in enumerate(lines) if line.startswith("0.150,"))
    physical = text[: text.index("\r\n0.150,")].count("\n") + 2
    ragged = lines.copy()
    ragged[at] += ",extra"
    data.write_bytes("\r\n".join(ragged).encode())
    assert len(pd.read_csv(data, usecols=[U, Y])) == ROWS  # pandas lets it pass
    done = run("identify", str(data), "--input", U, "--output", Y, "--model", "arx:na=1,nb=1,nk=1")
    assert done.returncode == 2
    assert f"line {physical}: 6 fields, the header has 5" in done.stderr, done.stderr
    back = lines.copy()
    back[at] = back[at].replace("0.150,", "0.100,", 1)
    data.write_bytes("\r\n".join(back).encode())
    done = run("identify", str(data), "--input", U, "--output", Y, "--model", "arx:na=1,nb=1,nk=1")
    assert done.returncode == 2
    assert f"line {physical}: time 0.1 does not increase" in done.stderr, done.stderr
