"""The hardware adapter against a pymodbus 3.16.1 device (tests/python/modbus_device.py): every
data type and word order, with scaling, round-trips between `airmotor run` and pymodbus's own
codec (`convert_to_registers` / `convert_from_registers`); late replies and refused requests
end the run invalid, rows kept, with the safe values received by the device."""

from __future__ import annotations

import csv
import json
import struct
import subprocess
from pathlib import Path

import pytest
from pymodbus.client.mixin import ModbusClientMixin as Codec
from pymodbus.constants import ExcCodes

from airmotor_bin import runner_binary
from modbus_device import Device, Faults

T = Codec.DATATYPE
# (type, pymodbus type, word order, byte swap inside each register)
ORDERS = {"abcd": ("big", False), "cdab": ("little", False),
          "badc": ("big", True), "dcba": ("little", True)}
KINDS = {"u16": T.UINT16, "i16": T.INT16, "u32": T.UINT32, "i32": T.INT32, "f32": T.FLOAT32}


def swap_bytes(regs: list[int]) -> list[int]:
    return [((r & 0xFF) << 8) | (r >> 8) for r in regs]


def to_regs(raw, kind: str, order: str) -> list[int]:
    """pymodbus's encoding; `badc` / `dcba` are its `abcd` / `cdab` with each register's bytes
    swapped (pymodbus has word order only)."""
    word, swap = ORDERS[order]
    regs = Codec.convert_to_registers(raw, KINDS[kind], word_order=word)
    return swap_bytes(regs) if swap else regs


def from_regs(regs: list[int], kind: str, order: str):
    word, swap = ORDERS[order]
    return Codec.convert_from_registers(swap_bytes(regs) if swap else regs, KINDS[kind],
                                        word_order=word)


# name, type, order, gain, offset, engineering value written / read
CASES = [
    ("u16", "u16", "abcd", 1.0, 0.0, 4095.0),
    ("i16", "i16", "abcd", 1.0, 0.0, -1234.0),
    ("i16s", "i16", "abcd", 0.1, -50.0, -12.3),
    ("u32a", "u32", "abcd", 1.0, 0.0, 3_000_000_000.0),
    ("u32c", "u32", "cdab", 1.0, 0.0, 70_000.0),
    ("i32a", "i32", "abcd", 1.0, 0.0, -2_000_000_000.0),
    ("i32c", "i32", "cdab", 0.001, 0.0, -123.456),
    ("i32b", "i32", "badc", 1.0, 0.0, -70_000.0),
    ("i32d", "i32", "dcba", 1.0, 0.0, 123_456_789.0),
    ("f32a", "f32", "abcd", 1.0, 0.0, 3.25),
    ("f32c", "f32", "cdab", 1.0, 0.0, -465.125),
    ("f32b", "f32", "badc", 2.0, 1.0, 1.0e6),
    ("f32d", "f32", "dcba", 1.0, 0.0, -2.5e-3),
]


def width(kind: str) -> int:
    return 2 if kind in ("u32", "i32", "f32") else 1


def raw_of(value: float, kind: str, gain: float, offset: float):
    raw = (value - offset) / gain
    return raw if kind == "f32" else int(round(raw))


def device_file(path: Path, port: int) -> Path:
    """Write signals in holding registers from 0, read signals in input registers from 0 (and
    one holding register at 60, so the cycle uses FC 23), a coil and a discrete input."""
    lines = [f'[connection]\nhost = "127.0.0.1"\nport = {port}\nconnect_timeout_ms = 500\n'
             'request_timeout_ms = 20\n\n[safe_state]\nretry_ms = 1000\n']
    address = 0
    for name, kind, order, gain, offset, _ in CASES:
        for access, table in (("write", "holding"), ("read", "input")):
            lines.append(
                f'[[signal]]\nname = "{access[0]}_{name}"\naccess = "{access}"\n'
                f'table = "{table}"\naddress = {address}\ntype = "{kind}"\n'
                + (f'word_order = "{order}"\n' if width(kind) == 2 else "")
                + f"gain = {gain}\noffset = {offset}\n"
                + ("safe = %r\n" % offset if access == "write" else "")
            )
        address += width(kind)
    lines.append('[[signal]]\nname = "w_coil"\naccess = "write"\ntable = "coil"\naddress = 3\n'
                 "safe = 0\n")
    lines.append('[[signal]]\nname = "r_discrete"\naccess = "read"\ntable = "discrete"\n'
                 "address = 5\n")
    lines.append('[[signal]]\nname = "r_holding"\naccess = "read"\ntable = "holding"\n'
                 'address = 60\ntype = "i16"\n')
    path.write_text("\n".join(lines))
    return path


def scenario_file(path: Path, device: Path, stop: float) -> Path:
    text = (f"[experiment]\nstop = {stop}\nstep = 0.01\n\n"
            f'[[unit]]\nname = "dev"\nhardware = "{device}"\n\n')
    for name, *_, value in CASES:
        text += f'[[stimulus]]\ninput = "dev.w_{name}"\nkind = "constant"\nvalue = {value!r}\n\n'
    text += '[[stimulus]]\ninput = "dev.w_coil"\nkind = "step"\ninitial = 0.0\nfinal = 1.0\ntime = 0.05\n\n'
    path.write_text(text)
    return path


def read_values() -> dict[int, int]:
    regs: dict[int, int] = {}
    address = 0
    for _name, kind, order, gain, offset, value in CASES:
        for i, r in enumerate(to_regs(raw_of(value, kind, gain, offset), kind, order)):
            regs[address + i] = r
        address += width(kind)
    return regs


def run(tmp: Path, dev: Device, stop: float):
    device = device_file(tmp / "dev.toml", dev.port)
    scenario = scenario_file(tmp / "scenario.toml", device, stop)
    out = tmp / "out"
    proc = subprocess.run([str(runner_binary()), "run", str(scenario), "--out", str(out)],
                          capture_output=True, text=True, timeout=60)
    summary = json.loads((out / "summary.json").read_text()) if (out / "summary.json").exists() else None
    rows = list(csv.DictReader((out / "results.csv").open())) if (out / "results.csv").exists() else []
    return proc, summary, rows


def test_every_type_and_word_order_round_trips_through_pymodbus(tmp_path):
    with Device(inputs=read_values(), holding={60: 0xFFFE}, discrete={5: True}) as dev:
        proc, summary, rows = run(tmp_path, dev, 0.3)
        writes = list(dev.writes)
    assert proc.returncode == 0, proc.stderr
    assert summary["valid"] is True
    # One FC 23 writes the holding block and reads holding 60; the coil and the other tables
    # take a request each.
    assert summary["hardware"][0]["details"]["requests"] == [
        "FC 15 write coil 3", "FC 23 write holding 0..22, read holding 60",
        "FC 2 read discrete 5", "FC 4 read input 0..22"]
    last = rows[-1]
    # Reads: pymodbus encoded, airmotor decoded and scaled.
    for name, kind, _order, _gain, _offset, value in CASES:
        got = float(last[f"dev.r_{name}"])
        if kind == "f32":
            assert got == pytest.approx(value, rel=1e-6, abs=1e-6), name
        else:
            assert got == pytest.approx(value, rel=1e-12, abs=1e-9), name
    assert float(last["dev.r_discrete"]) == 1.0
    assert float(last["dev.r_holding"]) == -2.0
    # Writes: airmotor encoded, pymodbus decodes. The block starts at holding 0; the last
    # write is the safe state (each signal's offset, i.e. raw 0).
    blocks = [v for t, a, v in writes if t == "holding" and a == 0]
    assert len(blocks) > 10
    command, safe = blocks[-2], blocks[-1]
    address = 0
    for name, kind, order, gain, offset, value in CASES:
        regs = command[address:address + width(kind)]
        raw = from_regs(regs, kind, order)
        back = offset + gain * raw
        if kind == "f32":
            assert back == pytest.approx(value, rel=1e-6), name
        else:
            assert back == pytest.approx(value, abs=gain / 2 + 1e-9), name
        assert from_regs(safe[address:address + width(kind)], kind, order) == 0, name
        address += width(kind)
    coil = [v for t, a, v in writes if t == "coil" and a == 3]
    assert coil[-2] == [1] and coil[-1] == [0]


@pytest.mark.parametrize(
    "faults, reason",
    [
        (Faults(delay_after=60, delay_s=0.05), "no reply within 20 ms"),
        (Faults(exception_after=60, exception=ExcCodes.ILLEGAL_ADDRESS, exception_fcs={4}),
         "Modbus exception 2 (illegal data address)"),
    ],
    ids=["late", "exception"],
)
def test_faults_end_invalid_with_the_safe_values_received(tmp_path, faults, reason):
    with Device(inputs=read_values(), faults=faults) as dev:
        proc, summary, rows = run(tmp_path, dev, 5.0)
        safe = dev.last_write("holding", 0)
    assert proc.returncode == 1, proc.stderr
    assert summary["valid"] is False
    assert reason in summary["invalid"]["reason"]
    assert 5 < len(rows) < 500
    assert float(rows[-1]["time"]) == pytest.approx(summary["invalid"]["time"], abs=0.5)
    assert summary["hardware"][0]["details"]["safe_state"]["written"] is True
    address = 0
    for _name, kind, order, *_ in CASES:
        assert from_regs(safe[address:address + width(kind)], kind, order) == 0
        address += width(kind)
