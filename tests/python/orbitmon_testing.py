"""Shared helpers for the Python integration tests (run by ctest with Debian's /usr/bin/python3).

The register map comes from modbus_map/registers.csv (the machine-readable export of the one
table in code), never from addresses written here. The daemon is the built orbitmond, started
by the test on a simulated sieve with virtual time, an ephemeral port (its --port-file) and its
state in a temporary directory; stopped by PID with SIGTERM. Every wait is bounded.

Paths come from the environment ctest sets: ORBITMOND, ORBITMON_REGISTERS_CSV,
ORBITMON_SCENARIO_DIR, ORBITMON_MBPOLL; in a cross build also ORBITMOND_EMULATOR, the command
that runs the ARM orbitmond here as shell words ("'qemu-arm' '-L' 'SYSROOT'", split with shlex;
qemu passes SIGTERM on to the daemon).
"""

import csv
import math
import os
import shlex
import signal
import struct
import subprocess
import sys
import tempfile
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path


# pymodbus 3.0 imports its serial client too: scripts/bootstrap.sh installs python3-serial and
# python3-serial-asyncio (Debian only recommends them).
from pymodbus.client import ModbusTcpClient

UNIT_ID = 7  # not the default 1: a client that ignores the unit id fails
UNLOCK_KEY = 2718

# Status bits (docs/registers.md, "Status bits"; modbus_map/published_features.hpp).
DATA_VALID = 1 << 0
MACHINE_RUNNING = 1 << 1
CALIBRATED = 1 << 2
FIELD_REGISTERED = 1 << 4
SENSOR_FAULT = 1 << 5
FREQUENCY_VALID = 1 << 14

ORBIT_TYPES = {0: "dormant", 1: "linear", 2: "elliptical", 3: "circular"}
TYPE_COUNTS = {"u16": 1, "i16": 1, "u32": 2, "f32": 2}


def env_path(name):
    value = os.environ.get(name)
    if not value:
        raise RuntimeError(f"{name} is not set: run this test through ctest")
    return Path(value)


@dataclass(frozen=True)
class Register:
    name: str
    address: int  # 0-based wire address
    type: str  # u16, i16, u32, f32, ascii
    count: int
    unit: str
    scale: float
    access: str


def load_register_map(path=None):
    """name -> Register, from registers.csv (header checked)."""
    path = Path(path or env_path("ORBITMON_REGISTERS_CSV"))
    with path.open(newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        expected = ["name", "address", "type", "count", "unit", "scale", "access", "min", "max",
                    "description"]
        if reader.fieldnames != expected:
            raise ValueError(f"{path}: header {reader.fieldnames}, expected {expected}")
        regs = {}
        for row in reader:
            r = Register(row["name"], int(row["address"]), row["type"], int(row["count"]),
                         row["unit"], float(row["scale"]), row["access"])
            if r.name in regs:
                raise ValueError(f"{path}: register {r.name} listed twice")
            regs[r.name] = r
        return regs


def decode(reg, words):
    """The value of `reg` from its `reg.count` registers (ABCD word order, the default)."""
    if len(words) != reg.count:
        raise ValueError(f"{reg.name}: {len(words)} registers given, {reg.count} expected")
    if reg.type == "u16":
        return words[0]
    if reg.type == "i16":
        return struct.unpack(">h", struct.pack(">H", words[0]))[0]
    if reg.type == "u32":
        return (words[0] << 16) | words[1]
    if reg.type == "f32":
        return struct.unpack(">f", struct.pack(">HH", words[0], words[1]))[0]
    if reg.type == "ascii":
        raw = b"".join(struct.pack(">H", w) for w in words)
        return raw.rstrip(b"\0").decode("ascii")
    raise ValueError(f"{reg.name}: unknown type {reg.type}")


class Window:
    """Registers read in one request, decoded by name."""

    def __init__(self, regs, address, words):
        self.regs, self.address, self.words = regs, address, list(words)

    def __getitem__(self, name):
        reg = self.regs[name]
        start = reg.address - self.address
        if start < 0 or start + reg.count > len(self.words):
            raise KeyError(f"{name} ({reg.address}) is outside the window read "
                           f"({self.address} + {len(self.words)})")
        return decode(reg, self.words[start:start + reg.count])


def scenario_path(file_name):
    return env_path("ORBITMON_SCENARIO_DIR") / file_name


def running_frequency_hz(scenario):
    """The frequency of the scenario's first running segment (the paper scenarios hold one)."""
    with Path(scenario).open("rb") as f:
        data = tomllib.load(f)
    for seg in data["segment"]:
        if seg["state"] == "running":
            return float(seg["orbit"]["frequency_hz"])
    raise ValueError(f"{scenario}: no running segment")


class Daemon:
    """orbitmond on a scenario; a context manager that always stops (or kills) it."""

    def __init__(self, scenario, speed=10.0, ready_timeout_s=60.0):
        self.tmp = tempfile.TemporaryDirectory(prefix="orbitmon-py-")
        work = Path(self.tmp.name)
        self.port_file = work / "port"
        self.config = work / "orbitmon.toml"
        self.config.write_text(
            "[sensor]\nbackend = \"sim\"\n"
            f"[sensor.sim]\nscenario = \"{scenario}\"\n"
            "[acquisition]\nrealtime = false\n"
            f"[state]\ndirectory = \"{work / 'state'}\"\n"
            "[modbus]\nlisten_address = \"127.0.0.1\"\nport = 0\n"
            f"unit_id = {UNIT_ID}\nunlock_key = {UNLOCK_KEY}\n"
            "[log]\nlevel = \"info\"\n", encoding="utf-8")
        self.log_path = work / "stderr"
        self._log = self.log_path.open("wb")
        self.proc = subprocess.Popen(
            shlex.split(os.environ.get("ORBITMOND_EMULATOR", "")) +
            [str(env_path("ORBITMOND")), "--config", str(self.config), "--virtual-time",
             "--speed", str(speed), "--port-file", str(self.port_file)],
            stdout=subprocess.DEVNULL, stderr=self._log)
        self.port = None
        try:
            self._wait_ready(ready_timeout_s)
        except BaseException:
            self.close()
            raise

    def _wait_ready(self, timeout_s):
        regs = load_register_map()
        frame_counter = regs["frame_counter"]
        deadline = time.monotonic() + timeout_s
        problem = "no port file yet"
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"orbitmond exited with {self.proc.returncode} before it "
                                   f"was ready:\n{self.log()}")
            try:
                port = int(self.port_file.read_text().strip())
            except (OSError, ValueError):
                port = None
            if port:
                client = ModbusTcpClient("127.0.0.1", port=port, timeout=5)
                try:
                    if client.connect():
                        rr = client.read_holding_registers(frame_counter.address,
                                                           frame_counter.count, slave=UNIT_ID)
                        if not rr.isError():
                            self.port = port
                            return
                        problem = str(rr)
                    else:
                        problem = f"cannot connect to port {port}"
                finally:
                    client.close()
            time.sleep(0.01)
        raise RuntimeError(f"orbitmond not ready within {timeout_s} s ({problem}):\n{self.log()}")

    def log(self):
        self._log.flush()
        return self.log_path.read_text(errors="replace")

    def stop(self, timeout_s=10.0):
        """SIGTERM by PID; returns the exit status (raises if it does not stop in time)."""
        if self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGTERM)
        try:
            return self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.kill()
            raise

    def kill(self):
        if self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGKILL)
            self.proc.wait(timeout=10)

    def close(self):
        """Kills a daemon still running and removes its files."""
        self.kill()
        self._log.close()
        self.tmp.cleanup()

    def __enter__(self):
        return self

    def __exit__(self, *_exc):
        self.close()


def is_nan(value):
    return isinstance(value, float) and math.isnan(value)
