#!/usr/bin/python3
"""Reads a `candump -L` log with python-can and checks its frame counts.

usage: canlog.py LOG [--counts FILE] [--busload JSON --cycles N [--multiplexed NAME]...
                 [--less HEXID=N]...] [--fd] [--json]

  LOG             candump -L log (python-can: can.LogReader, which picks CanutilsLogReader)
  --counts FILE   frame counts per identifier counted independently (lines "HEXID COUNT",
                  e.g. by awk on the raw log in the VM): every count must be equal
  --busload JSON  `snake-busload --json` output for the run's rate and links; with
  --cycles N      the run's control periods: the frames counted per frame type must be the
                  report's frames per second times N periods / rate, the identifiers on
                  the bus must all be in the report
  --fd            every frame must be a CAN FD frame with the bit-rate switch (the CAN FD
                  layout, docs/wire.md); the FD frames per identifier and their lengths
                  are printed
  --json          print the counts as one JSON object {"HEXID": count, ...}

Exit 0 when every check holds, 1 when one fails (each failure is one line), 2 on bad input.
Run with /usr/bin/python3 (Debian's python3-can).
"""
import argparse
import json
import sys

try:
    import can
except ImportError:
    print("canlog.py: python-can missing (Debian python3-can; run with /usr/bin/python3)",
          file=sys.stderr)
    sys.exit(2)

# Frames sent below the control rate (heartbeat-like counters, navigation commands) start at a
# phase of their own: over N periods their count may differ from rate * time by one.
LOW_RATE_SLACK = 1


FD_SEEN = {}  # identifier -> (FD frames with BRS, set of lengths); classic frames: not counted


def read_counts(path):
    counts = {}
    n = 0
    try:
        for msg in can.LogReader(path):
            if msg.is_error_frame:
                raise ValueError("error frame in the log")
            counts[msg.arbitration_id] = counts.get(msg.arbitration_id, 0) + 1
            if msg.is_fd and msg.bitrate_switch:
                k, lens = FD_SEEN.get(msg.arbitration_id, (0, set()))
                FD_SEEN[msg.arbitration_id] = (k + 1, lens | {msg.dlc})
            n += 1
    except (OSError, ValueError) as e:
        print(f"canlog.py: {path}: {e}", file=sys.stderr)
        sys.exit(2)
    return counts, n


def read_count_file(path):
    want = {}
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            parts = line.split()
            if not parts:
                continue
            try:
                want[int(parts[0], 16)] = int(parts[1])
            except (IndexError, ValueError):
                print(f"canlog.py: {path}:{lineno}: want 'HEXID COUNT', got {line.strip()!r}",
                      file=sys.stderr)
                sys.exit(2)
    return want


def main():
    ap = argparse.ArgumentParser(usage=__doc__.split("\n\n")[1].strip()[len("usage: "):])
    ap.add_argument("log")
    ap.add_argument("--counts")
    ap.add_argument("--busload")
    ap.add_argument("--cycles", type=int)
    ap.add_argument("--multiplexed", action="append", default=[])
    ap.add_argument("--less", action="append", default=[])
    ap.add_argument("--fd", action="store_true")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    if (a.busload is None) != (a.cycles is None):
        ap.error("--busload and --cycles go together")

    counts, total = read_counts(a.log)
    bad = []
    if a.json:
        print(json.dumps({f"{k:03X}": v for k, v in sorted(counts.items())}))
    else:
        print(f"canlog.py: {a.log}: {total} frames, {len(counts)} identifiers (python-can {can.__version__})")

    if a.fd:
        for i in sorted(counts):
            k, lens = FD_SEEN.get(i, (0, set()))
            if k != counts[i]:
                bad.append(f"id {i:03X}: {counts[i] - k} of {counts[i]} frames are not CAN FD "
                           f"frames with the bit-rate switch")
            elif not a.json:
                print(f"canlog.py: id {i:03X}: {k} CAN FD frames (BRS), length {sorted(lens)}")
    if a.counts:
        want = read_count_file(a.counts)
        for i in sorted(set(want) | set(counts)):
            if want.get(i, 0) != counts.get(i, 0):
                bad.append(f"id {i:03X}: python-can read {counts.get(i, 0)} frames, "
                           f"{a.counts} says {want.get(i, 0)}")

    if a.busload:
        with open(a.busload) as f:
            rep = json.load(f)
        rate = rep["rate"]
        less = {}
        for item in a.less:
            try:
                k, v = item.split("=")
                less[int(k, 16)] = int(v)
            except ValueError:
                ap.error(f"--less {item!r}: want HEXID=N")
        adj = {i: n - less.get(i, 0) for i, n in counts.items()}
        seen = set()
        for fr in rep["frames"]:
            if fr["name"] in a.multiplexed:
                # One identifier, all the multiplexed frames of a period on it.
                groups = [(fr["id"], fr["frames_per_s"])]
            else:
                # frames_per_s counts the whole group (JOINT_STATE: one id per joint node).
                groups = [(fr["id"] + k, fr["frames_per_s"] / fr["ids"]) for k in range(fr["ids"])]
            for i, per_s in groups:
                seen.add(i)
                want = per_s * a.cycles / rate
                slack = 0 if per_s >= rate else LOW_RATE_SLACK
                got = adj.get(i, 0)
                if abs(got - want) > slack:
                    bad.append(f"{fr['name']} id {i:03X}: {got} frames in the log, the bus-load "
                               f"report gives {want:g} for {a.cycles} periods at {rate} Hz")
                elif not a.json:
                    print(f"canlog.py: {fr['name']} id {i:03X}: {got} frames, report {want:g}")
        for i in sorted(set(counts) - seen):
            bad.append(f"id {i:03X}: {counts[i]} frames on the bus, not in the bus-load report")

    for b in bad:
        print("canlog.py: " + b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
