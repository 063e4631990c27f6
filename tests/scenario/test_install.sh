#!/bin/sh
# make install (PREFIX, DESTDIR) gives headers, libadse.a and adse.pc that a
# separate project builds and links against.
set -u
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
pass=0; fail=0
make --no-print-directory install DESTDIR="$T/root" PREFIX=/opt/adse > "$T/log" 2>&1 && pass=$((pass + 1)) || { fail=$((fail + 1)); cat "$T/log"; }
for f in include/adse/agent.h include/adse/config.h lib/libadse.a lib/pkgconfig/adse.pc; do
    [ -f "$T/root/opt/adse/$f" ] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL missing $f"; }
done
# Only the seam headers and what they include are installed, and each compiles on its own against
# the installed tree (no header of lib/include/adse/ outside that set is needed).
for h in config status params agent msg rigidity; do
    [ -f "lib/include/adse/$h.h" ] || continue
    [ -f "$T/root/opt/adse/include/adse/$h.h" ] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL seam header adse/$h.h not installed"; }
done
n_inst=0; n_bad=0
for f in "$T"/root/opt/adse/include/adse/*.h; do
    n_inst=$((n_inst + 1))
    printf '#include <adse/%s>\n' "$(basename "$f")" > "$T/one.c"
    if ! cc -std=c99 -fsyntax-only -I"$T/root/opt/adse/include" "$T/one.c" 2>"$T/one.log"; then
        n_bad=$((n_bad + 1)); echo "FAIL installed adse/$(basename "$f") does not compile alone:"; cat "$T/one.log"
    fi
done
n_all=$(ls lib/include/adse/*.h | wc -l)
if [ "$n_bad" -ne 0 ]; then fail=$((fail + n_bad))
elif [ "$n_inst" -lt "$n_all" ]; then pass=$((pass + 1)); echo "ok   $n_inst of $n_all lib headers installed (the rest are internal), each compiles alone"
else fail=$((fail + 1)); echo "FAIL all $n_all lib headers installed: internal headers leak into the public surface"; fi
cat > "$T/app.c" <<'C'
#include <adse/agent.h>
int main(void) { adse_params_t p; adse_params_default(&p); return adse_params_check(&p) == ADSE_OK ? 0 : 1; }
C
if cc "$T/app.c" $(PKG_CONFIG_SYSROOT_DIR="$T/root" PKG_CONFIG_PATH="$T/root/opt/adse/lib/pkgconfig" pkg-config --cflags --libs adse) -o "$T/app" && "$T/app"; then
    pass=$((pass + 1)); echo "ok   an external program builds with pkg-config adse and runs"
else
    fail=$((fail + 1)); echo "FAIL external build against the installed adse"
fi
# examples/three_agents.c: the 3-agent program a user writes against the installed library converges
PC="pkg-config --cflags --libs adse"
if cc -std=c99 -Wall -Wextra -Werror -pedantic examples/three_agents.c $(PKG_CONFIG_SYSROOT_DIR="$T/root" PKG_CONFIG_PATH="$T/root/opt/adse/lib/pkgconfig" $PC) -lm -o "$T/three" \
    && "$T/three" > "$T/three.out"; then
    pass=$((pass + 1)); echo "ok   examples/three_agents.c builds against the installed adse and converges:"; sed 's/^/     /' "$T/three.out"
else
    fail=$((fail + 1)); echo "FAIL examples/three_agents.c:"; cat "$T/three.out" 2>/dev/null
fi
echo "install: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
