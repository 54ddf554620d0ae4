"""A scripted Modbus TCP device on pymodbus 3.16.1, in-process, for the hardware adapter's peer
tests: 100 coils, discrete inputs, holding and input registers on 127.0.0.1 (a free port),
every write logged, and fault injection (answer late, refuse with an exception) counted in
requests from the first.

    with Device(inputs={0: 1234}) as dev:   # input register 0 holds 1234
        ... dev.port ...                      # run airmotor against it
        dev.writes                            # [(table, address, [values]), ...]
"""

from __future__ import annotations

import asyncio
import socket
import threading
from dataclasses import dataclass, field

from pymodbus.constants import ExcCodes
from pymodbus.server import ModbusTcpServer
from pymodbus.simulator import DataType, SimData, SimDevice

SIZE = 100
# Function codes by the table they touch.
TABLE = {1: "coil", 5: "coil", 15: "coil", 2: "discrete", 3: "holding", 6: "holding",
         16: "holding", 23: "holding", 4: "input"}
WRITES = {5, 6, 15, 16, 23}


def free_port() -> int:
    """A port free on 127.0.0.1 now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass
class Faults:
    """Fault injection, counted in requests (1 = the first)."""

    delay_after: int | None = None
    delay_s: float = 0.0
    exception_after: int | None = None
    exception: ExcCodes = ExcCodes.DEVICE_FAILURE
    # Function codes the exceptions apply to (None: all).
    exception_fcs: set[int] | None = None


@dataclass
class Device:
    """The device; a context manager that serves it on a thread of its own."""

    holding: dict[int, int] = field(default_factory=dict)
    inputs: dict[int, int] = field(default_factory=dict)
    coils: dict[int, bool] = field(default_factory=dict)
    discrete: dict[int, bool] = field(default_factory=dict)
    faults: Faults = field(default_factory=Faults)

    def __post_init__(self):
        self.port = free_port()
        self.requests = 0
        self.writes: list[tuple[str, int, list[int]]] = []
        self._lock = threading.Lock()
        self._loop = asyncio.new_event_loop()
        self._ready = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    async def _action(self, function_code, start_address, address, count, current_registers,
                      set_values):
        """Called by pymodbus for every request: log writes, inject faults."""
        _ = start_address, current_registers
        with self._lock:
            self.requests += 1
            n = self.requests
            if set_values is not None and function_code in WRITES:
                values = [int(v) for v in set_values]
                self.writes.append((TABLE[function_code], address, values))
        f = self.faults
        if f.delay_after is not None and n > f.delay_after:
            await asyncio.sleep(f.delay_s)
        if (f.exception_after is not None and n > f.exception_after
                and (f.exception_fcs is None or function_code in f.exception_fcs)):
            return f.exception
        _ = count
        return None

    def _blocks(self):
        def registers(values: dict[int, int]):
            return [SimData(a, values=values.get(a, 0), datatype=DataType.REGISTERS)
                    for a in range(SIZE)]

        def bits(values: dict[int, bool]):
            return [SimData(a, values=bool(values.get(a, False)), datatype=DataType.BITS)
                    for a in range(SIZE)]

        return (bits(self.coils), bits(self.discrete), registers(self.holding),
                registers(self.inputs))

    def _run(self):
        asyncio.set_event_loop(self._loop)

        async def serve():
            device = SimDevice(0, simdata=self._blocks(), action=self._action)
            self._server = ModbusTcpServer(device, address=("127.0.0.1", self.port))
            self._ready.set()
            await self._server.serve_forever()

        try:
            self._loop.run_until_complete(serve())
        except asyncio.CancelledError:
            pass

    def __enter__(self) -> "Device":
        self._thread.start()
        self._ready.wait(5)
        # serve_forever binds asynchronously: wait until the port accepts.
        for _ in range(200):
            try:
                with socket.create_connection(("127.0.0.1", self.port), timeout=0.05):
                    break
            except OSError:
                threading.Event().wait(0.01)
        return self

    def __exit__(self, *exc):
        fut = asyncio.run_coroutine_threadsafe(self._server.shutdown(), self._loop)
        try:
            fut.result(5)
        except Exception:  # noqa: BLE001 - shutting down a test server
            pass
        self._thread.join(5)

    def last_write(self, table: str, address: int) -> list[int] | None:
        """The values of the last write starting at `address` of `table`."""
        with self._lock:
            for t, a, v in reversed(self.writes):
                if t == table and a == address:
                    return v
        return None
