"""DBC cross-check: the C codec against cantools and wire/snake.dbc.

Run by tests/bus/test_dbc.sh inside a virtual environment that has cantools.
Both directions, with random physical values in every signal's range:
  C encodes -> cantools decodes;  cantools encodes (CRC added here) -> C decodes.
The CRC is computed here independently (CRC-8 SAE J1850, docs/wire.md) and checked.
"""
import random
import struct
import subprocess
import sys

import cantools

DBC, CODEC = sys.argv[1], sys.argv[2]
ROUNDS = 40  # random frames per message and direction
db = cantools.database.load_file(DBC)
rng = random.Random(20261213)


def crc8(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def e2e_crc(frame_id, data):
    return crc8(bytes([frame_id & 0xFF, frame_id >> 8]) + bytes(data[1:]))


def tolerance(sig, v):
    # A physical value survives a round trip within half a count, plus the float32
    # rounding of the value in the C codec (2^-23 relative, doubled for the scaling).
    return 0.0 if sig.is_float else sig.scale * 0.5 + abs(v) * 2.0 ** -22


def random_values(msg):
    vals = {}
    mux = None
    if msg.is_multiplexed():
        mux = rng.randrange(0, 11)
    for sig in msg.signals:
        if sig.name == "CRC":
            vals[sig.name] = 0
        elif sig.name == "Alive":
            vals[sig.name] = rng.randrange(16)
        elif sig.is_multiplexer:
            vals[sig.name] = mux
        elif sig.multiplexer_ids is not None and mux not in sig.multiplexer_ids:
            continue
        elif sig.is_float:
            vals[sig.name] = struct.unpack("<f", struct.pack("<f", rng.uniform(-4, 4)))[0]
        elif sig.scale == 1:
            vals[sig.name] = rng.randint(int(sig.minimum), int(sig.maximum))
        else:
            lo, hi = sig.minimum, sig.maximum
            vals[sig.name] = rng.uniform(lo, hi) * 0.999
    return vals


def run(mode, lines):
    out = subprocess.run([CODEC, mode], input="\n".join(lines) + "\n", capture_output=True,
                         text=True, check=True).stdout.splitlines()
    assert len(out) == len(lines), (mode, len(out), len(lines))
    return out


failures = 0
cases = 0


def check(cond, what):
    global failures, cases
    cases += 1
    if not cond:
        failures += 1
        print("FAIL", what)


# C encodes, cantools decodes.
plan = [(msg, random_values(msg)) for msg in db.messages for _ in range(ROUNDS)]
lines = [m.name + " " + " ".join(f"{k}={v!r}" for k, v in vals.items() if k != "CRC")
         for m, vals in plan]
for (msg, vals), enc in zip(plan, run("encode", lines)):
    fid, dlc, hexdata = enc.split()
    data = bytes.fromhex(hexdata)
    check(int(fid, 16) == msg.frame_id and int(dlc) == msg.length, f"{msg.name}: id/dlc {enc}")
    check(data[0] == e2e_crc(msg.frame_id, data), f"{msg.name}: CRC {enc}")
    dec = db.decode_message(msg.frame_id, data, decode_choices=False)
    for k, v in vals.items():
        if k == "CRC":
            continue
        sig = msg.get_signal_by_name(k)
        check(abs(dec[k] - v) <= tolerance(sig, v), f"{msg.name}.{k}: sent {v}, cantools {dec[k]}")

# cantools encodes, C decodes.
plan = []
for msg in db.messages:
    for _ in range(ROUNDS):
        vals = random_values(msg)
        data = bytearray(msg.encode(vals, strict=True))
        data[0] = e2e_crc(msg.frame_id, data)
        plan.append((msg, vals, bytes(data)))
lines = [f"{m.frame_id:03X} {len(d)} {d.hex().upper()}" for m, _, d in plan]
for (msg, vals, data), dec in zip(plan, run("decode", lines)):
    parts = dec.split()
    check(parts[0] == "ok" and parts[1] == msg.name, f"{msg.name}: C says {dec}")
    if parts[0] != "ok":
        continue
    got = dict(p.split("=") for p in parts[2:])
    for k, v in got.items():
        sig = msg.get_signal_by_name(k)
        ref = vals[k]
        if sig.is_float:
            ok = struct.pack("<f", float(v)) == struct.pack("<f", ref)
        else:
            ok = abs(float(v) - ref) <= tolerance(sig, ref)
        check(ok, f"{msg.name}.{k}: cantools sent {ref}, C decoded {v}")

# A corrupted byte is rejected by C as a CRC error (verdict 3).
msg, vals, data = plan[0]
bad = bytearray(data)
bad[2] ^= 0x01
dec = run("decode", [f"{msg.frame_id:03X} {len(bad)} {bad.hex().upper()}"])[0]
check(dec == "reject 3", f"corrupted {msg.name}: C says {dec}")

print(f"{cases} checks over {len(db.messages)} messages, {failures} failures")
sys.exit(1 if failures else 0)
