#!/usr/bin/env bash
# The DBC describes the C codec: encode in C / decode with cantools, and back.
# Makes a virtual environment under build/ with cantools from PyPI (once).
set -eu
cd "$(dirname "$0")/../.."
venv=build/venv-cantools
if ! "$venv/bin/python" -c 'import cantools' 2>/dev/null; then
  /usr/bin/python3 -m venv "$venv"
  if ! "$venv/bin/pip" install -q cantools; then
    echo "cannot install cantools from PyPI into $venv (offline?)"; exit 77
  fi
fi
# The committed DBC is what the codec's table gives for the paper's 6-link robot.
build/bin/snake-canframe dbc --links 6 | cmp - wire/snake.dbc ||
  { echo "wire/snake.dbc differs from snake-canframe dbc --links 6"; exit 1; }
# Another robot: cantools reads its DBC, with the identifiers and lengths of the codec.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
build/bin/snake-canframe dbc --links 13 > "$tmp/snake13.dbc"
"$venv/bin/python" - "$tmp/snake13.dbc" <<'PY' || exit 1
import sys, cantools
db = cantools.database.load_file(sys.argv[1])
m = {x.name: x for x in db.messages}
joints = [n for n in m if n.startswith("JOINT_STATE_")]
torque = sorted((x.frame_id, x.length) for x in db.messages if x.name.startswith("TORQUE_CMD_"))
mux = [s for s in m["CTRL_TELEM"].signals if s.multiplexer_ids]
ok = len(joints) == 12 and torque == [(0x100, 8), (0x101, 8), (0x102, 8), (0x103, 8)] and len(mux) == 18
print(f"13 links: {len(joints)} joint frames, torque frames {torque}, {len(mux)} telemetry signals:",
      "ok" if ok else "WRONG")
sys.exit(0 if ok else 1)
PY
"$venv/bin/python" tests/bus/dbc_check.py wire/snake.dbc build/tests/wire-codec
# The CAN FD layout's DBC (16 links): committed = generated, every frame FD with BRS in
# cantools, the packed frames both ways; a 32-link robot's: 3 joint and 2 torque frames.
build/bin/snake-canframe dbc --links 16 --fd | cmp - wire/snake_fd.dbc ||
  { echo "wire/snake_fd.dbc differs from snake-canframe dbc --links 16 --fd"; exit 1; }
"$venv/bin/python" tests/bus/dbc_fd_check.py wire/snake_fd.dbc build/tests/wire-codec || exit 1
build/bin/snake-canframe dbc --links 32 --fd > "$tmp/snake32fd.dbc"
"$venv/bin/python" - "$tmp/snake32fd.dbc" <<'PY' || exit 1
import sys, cantools
db = cantools.database.load_file(sys.argv[1])
fd = sorted((x.frame_id, x.length) for x in db.messages if "_FD_" in x.name)
ok = fd == [(0x140, 64), (0x141, 5), (0x340, 64), (0x341, 64), (0x342, 7)] and all(m.is_fd for m in db.messages)
print(f"32 links, CAN FD: packed frames {[(hex(i), n) for i, n in fd]}:", "ok" if ok else "WRONG")
sys.exit(0 if ok else 1)
PY
