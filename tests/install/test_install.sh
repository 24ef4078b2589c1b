#!/usr/bin/env bash
# `make install` honours PREFIX and DESTDIR: programs, libraries (static and versioned
# shared), headers, the generated LCM headers, the .lcm files and a pkg-config file per
# library land under DESTDIR/PREFIX, the .pc files name PREFIX, and for every installed
# library a program built only from the installed headers and its pkg-config flags links
# and runs, once against the shared library and once against the static one.  No library
# of the programs' own (libsnakerun, libsnaketools, ...) is installed.
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d build/test-logs/test_install.XXXXXX)
dest=$PWD/$work/root
prefix=/opt/snake
fail() { echo "FAIL: $*"; exit 1; }
make --no-print-directory -s install DESTDIR="$dest" PREFIX="$prefix" >"$work/install.log" 2>&1 \
  || { cat "$work/install.log"; fail "make install"; }
root=$dest$prefix
LIBS_INSTALLED="snakekernel snakewire snakectl snakenav snakelcm snakeplant snakebus"
for f in bin/snake-run bin/snake-sim bin/snake-ctrl bin/snake-render include/snake/kernel.h \
         include/snakectl/controller.h include/snakewire/sw_wire.h include/snakeplant/nodes.h \
         include/snakebus/sb_bus.h include/snakenav/nav.h include/lcmtypes/snake_pose_t.h \
         share/snake/lcmtypes/pose_t.lcm; do
  [ -e "$root/$f" ] || fail "$prefix/$f not installed"
done
for l in $LIBS_INSTALLED; do
  for f in lib/lib$l.a lib/lib$l.so.0.1.0 lib/lib$l.so.0 lib/lib$l.so lib/pkgconfig/$l.pc; do
    [ -e "$root/$f" ] || fail "$prefix/$f not installed"
  done
  so=$(readelf -d "$root/lib/lib$l.so.0.1.0" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
  [ "$so" = "lib$l.so.0" ] || fail "lib$l.so.0.1.0: soname '$so', want lib$l.so.0"
  grep -qx "prefix=$prefix" "$root/lib/pkgconfig/$l.pc" || fail "$l.pc does not name prefix=$prefix"
done
extra=$(cd "$root/lib" && ls lib*.a | sed 's/^lib//; s/\.a$//' | grep -vxF -f <(tr ' ' '\n' <<<"$LIBS_INSTALLED") || true)
[ -z "$extra" ] || fail "installed without headers or .pc: $extra"

export PKG_CONFIG_SYSROOT_DIR="$dest" PKG_CONFIG_LIBDIR="$root/lib/pkgconfig"
# One program per library: NAME, then the C body (which prints one line and returns 0).
declare -A body
body[snakekernel]='#include <snake/kernel.h>
int main(void) { char err[160]; sk_model *m = sk_model_new(6);
  if (!m || sk_model_finish(m, err, sizeof err)) return 1;
  sk_data *d = sk_data_new(m); d->tau[0] = 0.1;
  if (sk_step(m, d, sk_default_dt(SK_RK4), SK_RK4) != SK_OK) return 1;
  /* one RK4 step from rest with tau_1 > 0 turns link 1 positively */
  printf("theta1 rate %.6g\n", d->qd[2]); int ok = d->qd[2] > 0;
  sk_data_free(d); sk_model_free(m); return ok ? 0 : 1; }'
body[snakewire]='#include <snakewire/sw_wire.h>
int main(void) { sw_tx tx; sw_rx rx; sw_frame f; sw_msg m; sw_tx_init(&tx); sw_rx_init(&rx);
  sw_pack_nav_cmd(&tx, &f, 0.5f, 0.1f, 0);
  printf("nav_cmd id 0x%03x accept %d\n", (unsigned)f.id, (int)sw_rx_accept(&rx, &f, 5, &m));
  return sw_rx_accept(&rx, &f, 5, &m) == SW_OK ? 1 : 0; /* a repeat is refused */ }'
body[snakectl]='#include <snakectl/controller.h>
int main(void) { sc_config cfg; static sc_ctrl c; sc_config_default(&cfg, 6);
  int st = (int)sc_init(&c, &cfg); printf("sc_init %d\n", st); return st; }'
body[snakenav]='#include <snakenav/nav.h>
int main(void) { sn_config cfg; char err[160]; sn_nav_config_default(&cfg);
  cfg.n_waypoints = 1; cfg.waypoints[0][0] = 2; cfg.waypoints[0][1] = 0;
  sn_nav *n = sn_nav_new(&cfg, err, sizeof err); if (!n) { printf("%s\n", err); return 1; }
  sn_pose p = {0}; sn_cmd c; sn_nav_step(n, &p, &c); /* the waypoint is straight ahead */
  printf("heading cmd %.3f speed cmd %.3f\n", c.heading, c.speed); sn_nav_free(n);
  return c.speed > 0 && c.heading > -0.1 && c.heading < 0.1 ? 0 : 1; }'
body[snakelcm]='#include <lcmtypes/snake_pose_t.h>
int main(void) { snake_pose_t p = {0}; int n = snake_pose_t_encoded_size(&p);
  printf("pose %d bytes\n", n); return n > 8 ? 0 : 1; }'
body[snakeplant]='#include <snakeplant/nodes.h>
int main(void) { static sp_nodes s; sw_frame f; sp_nodes_init(&s, 6, 1);
  sp_nodes_sync(&s, 7, &f); printf("sync id 0x%03x\n", (unsigned)f.id); return 0; }'
body[snakebus]='#include <snakebus/sb_bus.h>
int main(void) { sb_bus *a, *b; sw_frame f = {0}, g; if (sb_mem_pair(&a, &b, 8)) return 1;
  f.id = 0x123; f.dlc = 2; f.data[0] = 7; if (sb_send(a, &f) || sb_flush(a)) return 1;
  int r = sb_recv(b, &g, 0); printf("recv %d id 0x%03x\n", r, (unsigned)g.id);
  sb_close(a); sb_close(b); return g.id == 0x123 && g.data[0] == 7 ? 0 : 1; }'
# A build with SANITIZE=... installs sanitized libraries: the programs that use them are
# built with the same -fsanitize (the runtime must come first), as a user of that build would.
san=$(grep -o -- '-fsanitize=[a-z,]*' build/.config 2>/dev/null | head -n 1 || true)
for l in $LIBS_INSTALLED; do
  printf '#include <stdio.h>\n%s\n' "${body[$l]}" > "$work/use_$l.c"
  # shared: the .so through pkg-config, found at run time by LD_LIBRARY_PATH
  cc -std=c11 -Wall -Werror $san "$work/use_$l.c" $(pkg-config --cflags --libs $l) -o "$work/use_$l" \
    || fail "$l: a program does not build against the installed headers and shared library"
  readelf -d "$work/use_$l" | grep -q "NEEDED.*lib$l.so.0" || fail "$l: program not linked to lib$l.so.0"
  out=$(LD_LIBRARY_PATH="$root/lib" "$work/use_$l") || fail "$l (shared): '$out'"
  # static: the same flags, the archives preferred
  libs=$(for f in $(pkg-config --libs $l); do
           case $f in -lsnake*) echo "-Wl,-Bstatic $f -Wl,-Bdynamic" ;; *) echo "$f" ;; esac; done)
  cc -std=c11 -Wall -Werror $san "$work/use_$l.c" $(pkg-config --cflags $l) $libs -o "$work/use_${l}_static" \
    || fail "$l: a program does not build against the installed static library"
  ! readelf -d "$work/use_${l}_static" | grep -q "NEEDED.*libsnake" || fail "$l: static program needs a shared libsnake*"
  out2=$("$work/use_${l}_static") || fail "$l (static): '$out2'"
  [ "$out" = "$out2" ] || fail "$l: shared '$out' and static '$out2' differ"
  echo "$l: shared and static: $out"
done
rm -rf "$work"
echo "ok: installed under DESTDIR/$prefix; every installed library builds and runs, shared and static"
