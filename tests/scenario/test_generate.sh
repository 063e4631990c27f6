#!/bin/sh
# Generated scenarios through host_sim run (N up to this build's 8 agents), the build's limits
# named, the scale-invariant rigidity check at load, and the metrics' rates (host_sim/README.md,
# "Generated teams", "Metrics and their cost").
# Usage: test_generate.sh HOST_SIM PYTHON
set -u
HS=${1:?usage: test_generate.sh HOST_SIM PYTHON}; PY=${2:-python3}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
bad() { fail=$((fail + 1)); echo "FAIL $*"; }

# expect CODE 'substring of stderr' ARGS...
expect() {
    code=$1; want=$2; shift 2
    "$HS" "$@" >"$T/out" 2>"$T/err"; got=$?
    if [ "$got" -eq "$code" ] && grep -qF -- "$want" "$T/err"; then
        ok "exit $got: $*"
    else
        bad "exit $got (want $code, stderr should contain '$want'): $*"; sed 's/^/     | /' "$T/err"
    fi
}

"$HS" show paper-1 > "$T/base.json"
# gen NAME N GRAPH_JSON [KEY=JSON ...]: a scenario from paper-1's with "generate" for agents and edges
gen() {
    "$PY" - "$T/base.json" "$T/$1.json" "$2" "$3" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("agents", "edges", "n_agents"):
    d.pop(k, None)
d["name"] = "gen"
d["generate"] = {"n_agents": int(sys.argv[3]), "seed": 4,
                 "layout": {"kind": "random", "box_m": [6, 6, 3], "min_sep_m": 1.2, "center_m": [0, 0, 2]},
                 "graph": json.loads(sys.argv[4])}
json.dump(d, open(sys.argv[2], "w"))
PYEOF
}

for n in 4 5 8; do
    gen "g$n" "$n" '{"kind": "knn", "k": 3}'
    if "$HS" run --scenario-file "$T/g$n.json" --duration 1 --out "$T/o$n" --quiet >/dev/null 2>"$T/err" &&
        "$HS" run --scenario-file "$T/g$n.json" --duration 1 --out "$T/p$n" --quiet >/dev/null 2>>"$T/err" &&
        cmp -s "$T/o$n/timeseries.csv" "$T/p$n/timeseries.csv"; then
        ok "generated $n agents (random, 3-nearest) run, twice byte-identical"
    else
        bad "generated $n agents"; sed 's/^/     | /' "$T/err"
    fi
done
gen g20 20 '{"kind": "knn", "k": 3}'
expect 2 "field 'generate.n_agents': generates 20 agents; this build runs at most 8 per team (ADSE_MAX_AGENTS" \
    run --scenario-file "$T/g20.json" --out "$T/x"
gen c8 8 '{"kind": "complete"}'
expect 2 "field 'generate.graph': agent 0 gets 7 neighbours; this build supports at most 6 (ADSE_MAX_NEIGHBORS" \
    run --scenario-file "$T/c8.json" --out "$T/x"
gen ring 6 '{"kind": "ring"}'
expect 2 "not infinitesimally bearing rigid: rank" run --scenario-file "$T/ring.json" --out "$T/x"

# the base formation scaled: accepted (the check is scale-invariant); coincident agents named
for f in 100 0.01; do
    "$PY" -c "
import json; d = json.load(open('$T/base.json'))
for a in d['agents']:
    a['p'] = [x * $f for x in a['p']]; a['p_hat0'] = [x * $f for x in a['p_hat0']]
json.dump(d, open('$T/s$f.json', 'w'))"
    if "$HS" run --scenario-file "$T/s$f.json" --duration 0.01 --out "$T/s$f" --quiet >/dev/null 2>"$T/err"; then
        ok "the base formation x$f is accepted"
    else
        bad "the base formation x$f"; sed 's/^/     | /' "$T/err"
    fi
done
"$PY" -c "
import json; d = json.load(open('$T/base.json')); d['agents'][4]['p'] = list(d['agents'][1]['p'])
json.dump(d, open('$T/co.json', 'w'))"
expect 2 "field 'edges': the initial framework with these edges: agents 1 and 4 coincide" \
    run --scenario-file "$T/co.json" --out "$T/x"

# the metrics' rates: global_every = log_every is the default, byte for byte; other values are checked
"$HS" run --scenario paper-1 --duration 2 --out "$T/m0" --quiet >/dev/null
"$HS" run --scenario paper-1 --duration 2 --global-every 25 --out "$T/m1" --quiet >/dev/null
"$PY" -c "
import json; d = json.load(open('$T/base.json')); d['metrics'] = {'global_every': 25, 'scale_every': 1}
json.dump(d, open('$T/m2.json', 'w'))"
"$HS" run --scenario-file "$T/m2.json" --duration 2 --out "$T/m2" --quiet >/dev/null
if cmp -s "$T/m0/timeseries.csv" "$T/m1/timeseries.csv" && cmp -s "$T/m0/timeseries.csv" "$T/m2/timeseries.csv"; then
    ok "metrics.global_every 25 / --global-every 25 (= log_every) and scale_every 1 are the defaults, byte for byte"
else
    bad "the metrics' default rates change the timeseries"
fi
"$HS" run --scenario paper-1 --duration 2 --global-every 200 --out "$T/m3" --quiet >/dev/null
if "$PY" -c "
import csv, sys
a = list(csv.DictReader(open('$T/m0/timeseries.csv'))); b = list(csv.DictReader(open('$T/m3/timeseries.csv')))
same = all(x[k] == y[k] for x, y in zip(a, b) for k in x if k != 'lambda6B')
held = b[1]['lambda6B'] == b[0]['lambda6B'] and b[8]['lambda6B'] != b[7]['lambda6B']
sys.exit(0 if same and held and len(a) == len(b) else 1)"; then
    ok "--global-every 200: lambda6B is held between its evaluations (every 8th row), every other column unchanged"
else
    bad "--global-every 200"
fi
expect 2 "--global-every 0: expected an integer in [1, 1000000]" run --scenario paper-1 --global-every 0 --out "$T/x"
"$PY" -c "
import json; d = json.load(open('$T/base.json')); d['metrics'] = {'global': 5}
json.dump(d, open('$T/m4.json', 'w'))"
expect 2 "field 'metrics.global': unknown key (allowed here: global_every, scale_every)" \
    run --scenario-file "$T/m4.json" --out "$T/x"

echo "generate: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
