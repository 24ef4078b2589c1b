# proc.sh: process helpers shared by the host tests (tests/bus/lib.sh, bash) and the vcan
# tests (tests/vm/lib.sh, POSIX sh: also the VM's busybox sh).  Sourced.

# catches PID SIGNO: waits (up to 60 s) until process PID has a handler for signal SIGNO
# (its SigCgt mask in /proc); fails when the process is gone or never catches it.  A
# signal sent before that (the dynamic loader, a sanitizer's start) takes its default
# action, which no program can change.
catches() {
  _c_n=0
  while [ "$_c_n" -lt 1200 ]; do
    _c_m=$(sed -n 's/^SigCgt:[[:space:]]*//p' "/proc/$1/status" 2>/dev/null) || return 1
    [ -n "$_c_m" ] || return 1
    [ $(( 0x$_c_m >> ($2 - 1) & 1 )) -eq 1 ] && return 0
    sleep 0.05; _c_n=$((_c_n + 1))
  done
  return 1
}
