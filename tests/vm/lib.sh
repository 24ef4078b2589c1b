# Shared part of the SocketCAN tests in tests/vm/ (POSIX sh: it also runs under the VM's
# busybox sh).  A test script defines
#   inner        runs on a vcan interface $CAN_IF and writes its files to $OUT; exit 0 = pass
#   host_check   (optional) runs afterwards on the host, in the repo, with $OUT holding the
#                files inner wrote (python-can and other host-only checks)
#   VM_FILES     repo-relative files inner needs (programs get their shared libraries;
#                lib.sh and tests/lib/proc.sh come anyway)
#   VM_PYTHON    (optional) python modules inner imports in the VM (run-in-vm.sh --python)
#   VM_ENV       (optional) names of environment variables passed on to inner in the VM
#                (those set on the host; direct mode has them anyway)
# and ends with `vcan_test_main "$@"`.  Where inner runs:
#   VCAN_MODE=direct  on this host: $CAN_IF if it names an existing CAN interface, else a
#                     fresh vcan interface (needs root and the vcan module), removed afterwards
#   VCAN_MODE=vm      in the VM of scripts/vm/run-in-vm.sh (qemu, TCG), on its vcan0
#   VCAN_MODE=auto    (default) direct when this host's kernel has vcan, else vm, else skip (77)
# VCAN_KEEP=DIR keeps the files inner wrote in DIR.

. "$(dirname "$0")/../lib/proc.sh" # catches PID SIGNO

vt_name=$(basename "$0" .sh)
# The script as seen from the repo root (vcan_test_main changes there).
vt_self=tests/vm/$(basename "$0")

say() { printf '%s: %s\n' "$vt_name" "$*"; }
# A failing test also stops what it started in the background (listed in vt_pids).
vt_pids=
fail() {
  printf '%s: FAIL: %s\n' "$vt_name" "$*" >&2
  for p in $vt_pids ${candump_pid:-}; do kill "$p" 2>/dev/null; done
  exit 1
}
# VT_SKIP_STATUS: a benchmark sets 0 (make bench goes on past a skip or a failure), a test
# keeps 77 (skipped).
skip() { printf '%s: SKIP: %s\n' "$vt_name" "$*"; exit "${VT_SKIP_STATUS:-77}"; }

# Milliseconds of uptime (busybox date has no %N): only for durations printed in reports.
now_ms() {
  if [ -r /proc/uptime ]; then awk '{ printf "%d\n", $1 * 1000 }' /proc/uptime; else echo 0; fi
}

# Receivers with no filter on $CAN_IF (candump without filters is one), from the kernel's list.
rx_all_count() {
  awk -v i="$CAN_IF" '$1 == i && $NF == "raw" { n++ } END { print n + 0 }' \
    /proc/net/can/rcvlist_all 2>/dev/null || echo 0
}

# Starts `candump -L $CAN_IF` writing FILE and waits until its socket is bound, so no frame
# sent afterwards is missed.  Sets candump_pid.
start_candump() { # FILE [candump options]
  f=$1; shift
  before=$(rx_all_count)
  # As root, a socket buffer that holds a whole test's frames (SO_RCVBUFFORCE): under TCG a
  # recorder starved of CPU by the two processes it records would otherwise drop frames
  # (seen: 0.5 % of a lockstep run lost at load 4), and the counts below would not add up.
  if [ "$(id -u)" -eq 0 ]; then set -- -r $((64 * 1024 * 1024)) "$@"; fi
  candump -L "$@" "$CAN_IF" > "$f" &
  candump_pid=$!; vt_pids="$vt_pids $!"
  if [ ! -r /proc/net/can/rcvlist_all ]; then sleep 1; return 0; fi
  i=0
  while [ "$(rx_all_count)" -le "$before" ]; do
    i=$((i + 1))
    [ $i -le 200 ] || fail "candump on $CAN_IF did not start within 20 s"
    kill -0 "$candump_pid" 2>/dev/null || fail "candump on $CAN_IF exited at start"
    sleep 0.1
  done
}

# Receivers with a filter for HEXID on $CAN_IF (lists rx_fil and rx_sff of the kernel).
rx_id_count() { # HEXID
  cat /proc/net/can/rcvlist_fil /proc/net/can/rcvlist_sff 2>/dev/null |
    awk -v i="$CAN_IF" -v id="$1" '$1 == i && toupper($2) == toupper(id) && $NF == "raw" { n++ }
                                   END { print n + 0 }'
}

# Starts `candump -n N $CAN_IF,HEXID:7FF` (it ends after N frames of HEXID, or fails after 60 s)
# and waits until its socket is bound.  Sets waiter_pid.
start_waiter() { # HEXID N
  before=$(rx_id_count "$1")
  timeout 60 candump -n "$2" "$CAN_IF,$1:7FF" > /dev/null &
  waiter_pid=$!; vt_pids="$vt_pids $!"
  if [ ! -r /proc/net/can/rcvlist_fil ]; then sleep 1; return 0; fi
  i=0
  while [ "$(rx_id_count "$1")" -le "$before" ]; do
    i=$((i + 1))
    [ $i -le 200 ] || fail "candump for id $1 on $CAN_IF did not start within 20 s"
    sleep 0.05
  done
}

stop_candump() {
  # candump ends its loop on SIGINT/SIGTERM and flushes its output.
  kill -INT "$candump_pid" 2>/dev/null
  wait "$candump_pid" 2>/dev/null || true
}

# The frames of a candump -L log without timestamp and interface: "ID#DATA" per line.
frames_of() { sed -e 's/^([0-9.]*) [^ ]* //' "$1"; }

# Frames per identifier of a candump -L log, counted from its text: "HEXID COUNT" lines.
count_ids() { frames_of "$1" | awk -F'#' '{ n[$1]++ } END { for (i in n) print i, n[i] }' | sort; }

# CRC-8 SAE J1850 (polynomial 0x1D, initial value 0xFF, final XOR 0xFF) of the byte values
# given, bit by bit in shell arithmetic: an encoder independent of the project's codec.
crc8_j1850() {
  c=255
  for b in "$@"; do
    c=$(( c ^ b )); k=0
    while [ $k -lt 8 ]; do
      if [ $(( c & 128 )) -ne 0 ]; then c=$(( ((c << 1) ^ 0x1D) & 255 )); else c=$(( (c << 1) & 255 )); fi
      k=$((k + 1))
    done
  done
  echo $(( c ^ 255 ))
}

# A NAV_CMD frame for cansend, as docs/wire.md and snake.dbc lay it out: id 0x010, 6 bytes:
# CRC (over the id's low and high byte, then bytes 1..5), alive counter (low nibble) and flags
# (high nibble: bit 0 start, bit 1 stop), heading in mrad (int16 LE), speed in 0.1 mm/s
# (int16 LE).  Arguments are integers: HEADING_MRAD SPEED_0.1MM/S FLAGS ALIVE.
nav_cmd_frame() {
  h=$(( $1 & 0xFFFF )); v=$(( $2 & 0xFFFF )); b1=$(( (($3 & 15) << 4) | ($4 & 15) ))
  e2e_frame 010 $b1 $(( h & 255 )) $(( h >> 8 )) $(( v & 255 )) $(( v >> 8 ))
}

# Any frame protected the same way: "HEXID#" then the CRC over the identifier's low and high
# byte and the given bytes, then those bytes (so a frame of any length or id can be made).
e2e_frame() { # HEXID BYTE...
  id=$(( 0x$1 )); n=$1; shift
  printf '%s#%02X' "$n" "$(crc8_j1850 $(( id & 255 )) $(( id >> 8 )) "$@")"
  for b in "$@"; do printf '%02X' "$b"; done
  printf '\n'
}

# Host-side python checks (python-can).  Only test_direct_mode.sh runs host checks inside the
# VM (VCAN_VM=1), which has no python: there they are left out, saying so.
host_python() {
  if [ "${VCAN_VM:-0}" = 1 ] && [ ! -x /usr/bin/python3 ]; then
    say "no python in the VM: left out: python3 $*"; return 0
  fi
  /usr/bin/python3 "$@"
}

# Can this host make a vcan interface?  (Needs root and a kernel with the vcan module.)
host_has_vcan() {
  [ -d /sys/module/vcan ] || modprobe vcan 2>/dev/null || return 1
  probe=vcp$$
  ip link add dev "$probe" type vcan 2>/dev/null || return 1
  ip link delete "$probe" 2>/dev/null
  return 0
}

run_direct() {
  made_if=
  if [ -n "${CAN_IF:-}" ] && [ -e "/sys/class/net/$CAN_IF" ]; then
    say "running on this host's $CAN_IF"
  else
    CAN_IF=vt$$
    ip link add dev "$CAN_IF" type vcan || fail "cannot create vcan interface $CAN_IF (root and the vcan module are needed; or set VCAN_MODE=vm)"
    ip link set up "$CAN_IF" || fail "cannot set $CAN_IF up"
    made_if=$CAN_IF
    say "running on this host's new vcan interface $CAN_IF"
  fi
  export CAN_IF
  ( inner ); rc=$?
  [ -n "$made_if" ] && ip link delete "$made_if"
  return $rc
}

run_vm() {
  set -- --file tests/vm/lib.sh --file tests/lib/proc.sh --file "$vt_self"
  for f in $VM_FILES; do set -- "$@" --file "$f"; done
  [ -n "${VM_PYTHON:-}" ] && set -- "$@" --python "$VM_PYTHON"
  set -- "$@" -- env
  for v in ${VM_ENV:-}; do
    eval "[ -n \"\${$v+x}\" ]" && eval "set -- \"\$@\" \"$v=\$$v\""
  done
  scripts/vm/run-in-vm.sh --timeout "${VM_TIMEOUT:-300}" --out "$OUT" "$@" sh "$vt_self" --inner
}

vcan_test_main() {
  if [ "${1:-}" = "--inner" ]; then
    # In the VM (or called by hand on a host with vcan): $CAN_IF and $OUT come from outside.
    : "${CAN_IF:=vcan0}" "${OUT:=/out}"
    export CAN_IF OUT
    mkdir -p "$OUT"
    inner
    exit $?
  fi
  cd "$(dirname "$0")/../.." || exit 1
  mode=${VCAN_MODE:-auto}
  case "$mode" in
    auto)
      if [ -n "${CAN_IF:-}" ] && [ -e "/sys/class/net/$CAN_IF" ]; then mode=direct
      elif host_has_vcan; then mode=direct
      elif command -v qemu-system-x86_64 >/dev/null && scripts/vm/fetch-kernel.sh >/dev/null; then mode=vm
      else skip "this kernel has no vcan and the VM cannot run (qemu-system-x86 missing or kernel package not fetched: scripts/deps.sh)"
      fi ;;
    direct|vm) ;;
    *) echo "$vt_name: VCAN_MODE='$mode' is not one of auto, direct, vm" >&2; exit 2 ;;
  esac
  if [ -n "${VCAN_KEEP:-}" ]; then OUT=$VCAN_KEEP; mkdir -p "$OUT"; tmp_out=
  else OUT=$(mktemp -d "${TMPDIR:-/tmp}/$vt_name.XXXXXX"); tmp_out=$OUT
  fi
  export OUT
  vt_mode=$mode
  if [ "$mode" = direct ]; then run_direct; else run_vm; fi
  rc=$?
  if [ $rc -eq 0 ] && command -v host_check >/dev/null 2>&1; then
    ( host_check ); rc=$?
  fi
  [ -n "$tmp_out" ] && rm -rf "$tmp_out"
  if [ -n "${VT_SKIP_STATUS:-}" ]; then
    # A benchmark that cannot measure says so and lets `make bench` go on to the others.
    [ $rc -eq 0 ] || { say "FAILED ($mode, status $rc): no figures (the tests in tests/vm/ say why)"; rc=0; }
  elif [ $rc -eq 0 ]; then say "PASS ($mode)"; else say "FAIL ($mode, status $rc)"; fi
  exit $rc
}
