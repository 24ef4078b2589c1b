"""CAN FD DBC cross-check: the C codec's packed frames against cantools and wire/snake_fd.dbc.

Run by tests/bus/test_dbc.sh inside the cantools virtual environment.  Both directions,
with random physical values in every signal's range:
  C encodes -> cantools decodes;  cantools encodes (CRC-16 added here) -> C decodes.
The CRC-16/CCITT-FALSE is computed here with Python's binascii.crc_hqx, independently
of the C code, and checked; every frame must be an FD frame with the bit-rate switch.
"""
import binascii
import random
import subprocess
import sys

import cantools

DBC, CODEC = sys.argv[1], sys.argv[2]
ROUNDS = 40
db = cantools.database.load_file(DBC)
rng = random.Random(20261216)
failures = cases = 0


def check(cond, what):
    global failures, cases
    cases += 1
    if not cond:
        failures += 1
        print("FAIL", what)


def crc16(frame_id, data):
    return binascii.crc_hqx(bytes([frame_id & 0xFF, frame_id >> 8]) + bytes(data[2:]), 0xFFFF)


def run(mode, lines):
    out = subprocess.run([CODEC, mode], input="\n".join(lines) + "\n", capture_output=True,
                         text=True, check=True).stdout.splitlines()
    assert len(out) == len(lines), (mode, len(out), len(lines))
    return out


# Every frame of the FD DBC is an FD frame (VFrameFormat StandardCAN_FD); CANFD_BRS 1.
for m in db.messages:
    check(m.is_fd, f"{m.name} is not a CAN FD frame in the DBC")
    brs = m.dbc.attributes.get("CANFD_BRS") if m.dbc else None
    check(brs is not None and int(brs.value) == 1, f"{m.name}: CANFD_BRS not 1")

packed = [m for m in db.messages if "_FD_" in m.name]
check(len(packed) >= 2, "no packed frames in the FD DBC")
for msg in packed:
    sigs = [s for s in msg.signals if s.name not in ("CRC16", "Alive")]
    lines, vals = [], []
    for _ in range(ROUNDS):
        v = {s.name: rng.uniform(s.minimum, s.maximum) * 0.999 for s in sigs}
        v["Alive"] = rng.randrange(16)
        vals.append(v)
        lines.append(msg.name + " " + " ".join(f"{k}={x:.9g}" for k, x in v.items()))
    # C -> cantools
    for v, out in zip(vals, run("fd-encode", lines)):
        fid, length, hexs = out.split()
        data = bytes.fromhex(hexs)
        check(int(fid, 16) == msg.frame_id and int(length) == msg.length == len(data),
              f"{msg.name}: id/length {out[:12]} against the DBC's {msg.frame_id:#x}/{msg.length}")
        d = db.decode_message(msg.frame_id, data, decode_choices=False)
        check(d["CRC16"] == crc16(msg.frame_id, data), f"{msg.name}: CRC-16 differs from crc_hqx")
        check(d["Alive"] == v["Alive"], f"{msg.name}: Alive {d['Alive']} != {v['Alive']}")
        used = max(s.start + s.length for s in msg.signals) // 8
        check(all(b == 0 for b in data[used:]), f"{msg.name}: padding not zero")
        for s in sigs:
            check(abs(d[s.name] - v[s.name]) <= s.scale * 0.5 + abs(v[s.name]) * 2.0 ** -22,
                  f"{msg.name}.{s.name}: cantools {d[s.name]} from C, sent {v[s.name]}")
    # cantools -> C
    enc = []
    for v in vals:
        data = bytearray(db.encode_message(msg.frame_id, {**v, "CRC16": 0}, padding=False))
        data = data.ljust(msg.length, b"\0")
        c = crc16(msg.frame_id, data)
        data[0], data[1] = c & 0xFF, c >> 8
        enc.append(f"{msg.frame_id:03X} {len(data)} {data.hex().upper()}")
    for v, out in zip(vals, run("fd-decode", enc)):
        f = out.split()
        check(f[0] == "ok" and f[1] == msg.name, f"{msg.name}: C rejected cantools' frame: {out}")
        got = dict(x.split("=") for x in f[2:])
        for s in sigs:
            check(abs(float(got.get(s.name, "nan")) - v[s.name]) <= s.scale * 0.5 + abs(v[s.name]) * 2.0 ** -22,
                  f"{msg.name}.{s.name}: C {got.get(s.name)} from cantools, sent {v[s.name]}")
    # one flipped bit in cantools' frame: C rejects it
    bad = enc[0].split()
    data = bytearray(bytes.fromhex(bad[2]))
    data[len(data) // 2] ^= 0x08
    out = run("fd-decode", [f"{bad[0]} {bad[1]} {data.hex().upper()}"])[0]
    check(out.startswith("reject"), f"{msg.name}: a flipped bit was accepted: {out}")

print(f"CAN FD DBC {DBC}: {len(db.messages)} frames, {len(packed)} packed, {cases} checks, "
      f"{failures} failures")
sys.exit(1 if failures else 0)
