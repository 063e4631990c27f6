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
cat > "$T/app.c" <<'C'
#include <adse/agent.h>
int main(void) { adse_params_t p; adse_params_default(&p); return adse_params_check(&p) == ADSE_OK ? 0 : 1; }
C
if cc "$T/app.c" $(PKG_CONFIG_SYSROOT_DIR="$T/root" PKG_CONFIG_PATH="$T/root/opt/adse/lib/pkgconfig" pkg-config --cflags --libs adse) -o "$T/app" && "$T/app"; then
    pass=$((pass + 1)); echo "ok   an external program builds with pkg-config adse and runs"
else
    fail=$((fail + 1)); echo "FAIL external build against the installed adse"
fi
echo "install: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
