#!/usr/bin/python3
"""Follows an orbitmond --features-out file and prints one line per frame, the way a PLC poll
would show the live block. Stops when the daemon (PID given) has exited and the file is drained.
Until the Modbus server exists (issue 5) this stands in for the PLC-like poll of the demo."""
import json
import os
import sys
import time


def fmt(value, spec):
    return "   n/a" if value is None else format(value, spec)


def main(path, pid, timeout_s):
    deadline = time.monotonic() + timeout_s
    while not os.path.exists(path) and time.monotonic() < deadline:
        time.sleep(0.1)
    print(f"{'frame':>5} {'orbit':>10} {'f [Hz]':>9} {'±σ [Hz]':>9} {'phi_g°':>7} "
          f"{'PC1':>6} {'PC2':>6} {'ISO v_x':>8}  flags")
    with open(path, encoding="utf-8") as stream:
        while time.monotonic() < deadline:
            line = stream.readline()
            if not line:
                try:
                    os.kill(pid, 0)
                except OSError:
                    return 0  # daemon gone and nothing left to read
                time.sleep(0.2)
                continue
            f = json.loads(line)
            amp = f.get("pc_amplitude") or [None, None, None]
            iso = f.get("iso_velocity_rms_mm_s") or [None, None, None]
            flags = ",".join(x for x in f.get("flags", []) if x not in ("data_valid",))
            print(f"{f['frame']:>5} {f['orbit_type']:>10} {fmt(f.get('frequency_hz'), '9.4f')} "
                  f"{fmt(f.get('frequency_std_hz'), '9.5f')} {fmt(f.get('phi_g_deg'), '7.2f')} "
                  f"{fmt(amp[0], '6.2f')} {fmt(amp[1], '6.2f')} {fmt(iso[0], '8.2f')}  {flags}",
                  flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], int(sys.argv[2]), float(sys.argv[3])))
