#!/bin/sh
# host_sim command-line contract: bad input -> clear message naming the field
# and the expected value, exit code 2, no partial output.
# Usage: test_cli.sh HOST_SIM
set -u
HS=${1:?usage: test_cli.sh HOST_SIM}
T=$(mktemp -d)
trap 'chmod -R u+w "$T" 2>/dev/null; rm -rf "$T"' EXIT
pass=0; fail=0

# expect CODE 'substring of stderr' ARGS...
expect() {
    code=$1; want=$2; shift 2
    "$HS" "$@" >"$T/out" 2>"$T/err"; got=$?
    if [ "$got" -eq "$code" ] && grep -qF -- "$want" "$T/err"; then
        pass=$((pass + 1)); echo "ok   exit $got: $*"
    else
        fail=$((fail + 1)); echo "FAIL exit $got (want $code, stderr should contain '$want'): $*"; sed 's/^/     | /' "$T/err"
    fi
}
# no_output DIR: the folder holds no result files
no_output() {
    if [ -n "$(ls -A "$1" 2>/dev/null | grep -v '^$')" ]; then
        fail=$((fail + 1)); echo "FAIL partial output left in $1:"; ls -la "$1"
    else
        pass=$((pass + 1)); echo "ok   nothing left in $1"
    fi
}

expect 2 "unknown command" frobnicate
expect 2 "unknown built-in scenario" run --scenario paper-9 --out "$T/o1"
expect 2 "exactly one of --scenario" run --out "$T/o1"
expect 2 "--seed 'abc': expected an integer" run --scenario paper-1 --seed abc --out "$T/o1"
expect 2 "--seed '-3': expected an integer" run --scenario paper-1 --seed -3 --out "$T/o1"
expect 2 "--duration '0': expected seconds in (0, 3600]" run --scenario paper-1 --duration 0 --out "$T/o1"
expect 2 "--duration 'nan'" run --scenario paper-1 --duration nan --out "$T/o1"
expect 2 "unknown or incomplete option '--bogus'" run --scenario paper-1 --bogus
expect 2 "unknown or incomplete option '--out'" run --scenario paper-1 --out
no_output "$T/o1"

# scenario files: malformed JSON, wrong types, out of range, unknown keys
"$HS" show paper-1 > "$T/good.json" || { echo "FAIL show paper-1"; fail=$((fail + 1)); }
printf '{ "name": "x", ' > "$T/trunc.json"
expect 2 "trunc.json: line" run --scenario-file "$T/trunc.json" --out "$T/o2"
sed 's/"duration_s": 20.0/"duration_s": -1/' "$T/good.json" > "$T/neg.json"
expect 2 "field 'duration_s': value -1 is out of range, expected [0.002, 3600]" run --scenario-file "$T/neg.json" --out "$T/o2"
sed 's/"motion": "active"/"motion": "dance"/' "$T/good.json" > "$T/motion.json"
expect 2 "field 'motion': value \"dance\" is unknown" run --scenario-file "$T/motion.json" --out "$T/o2"
sed 's/"seed": 1,/"seed": 1, "sede": 2,/' "$T/good.json" > "$T/typo.json"
expect 2 "field 'sede': unknown key (allowed here: name, description, motion, duration_s, seed, tick_us, frame_us, log_every, n_agents, agents, edges, formation, sensors, link, integrator, params, randomize, generate, metrics, clocks)" run --scenario-file "$T/typo.json" --out "$T/o2"
sed 's/"loss": 0.0/"los": 0.0/' "$T/good.json" > "$T/typo2.json"
expect 2 "field 'link.los': unknown key (allowed here: latency_ticks, latency_s, jitter_s, loss, burst_loss, duplicate, bandwidth_Bps, bandwidth_burst_B, outages, reboots, frame_mtu)" run --scenario-file "$T/typo2.json" --out "$T/o2"
sed 's/"n_agents": 6/"n_agents": 5/' "$T/good.json" > "$T/nag.json"
expect 2 "field 'n_agents': is 5 but \"agents\" has 6 entries" run --scenario-file "$T/nag.json" --out "$T/o2"
/usr/bin/python3 -c "
import json,sys; d=json.load(open('$T/good.json')); d['edges']=[e for e in d['edges'] if e not in ([1,0],[2,1],[3,2],[4,3],[5,4])]; json.dump(d,open('$T/norecip.json','w'))"
expect 2 "field 'edges': no reciprocal pair (i, j) and (j, i)" run --scenario-file "$T/norecip.json" --out "$T/o2"
sed 's/"latency_ticks": 1/"latency_ticks": 0/' "$T/good.json" > "$T/lat.json"
expect 2 "field 'link.latency_ticks': value 0 is out of range, expected [1, 50]" run --scenario-file "$T/lat.json" --out "$T/o2"
sed 's/"frame_us": 20000/"frame_us": 20001/' "$T/good.json" > "$T/frame.json"
expect 2 "field 'frame_us': value 20001 is not a multiple of tick_us" run --scenario-file "$T/frame.json" --out "$T/o2"
sed 's/"tick_us": 2000/"tick_us": "fast"/' "$T/good.json" > "$T/type.json"
expect 2 "field 'tick_us': is a string, expected an integer" run --scenario-file "$T/type.json" --out "$T/o2"
/usr/bin/python3 -c "
import json,sys; d=json.load(open('$T/good.json')); d['agents'][2]['p']=[1,2]; json.dump(d,open('$T/vec.json','w'))"
expect 2 "field 'agents[2].p': is an array of the wrong length, expected an array of 3 numbers" run --scenario-file "$T/vec.json" --out "$T/o2"
/usr/bin/python3 -c "
import json,sys; d=json.load(open('$T/good.json')); d['edges']=[[0,1],[1,0],[1,2],[2,1],[2,3],[3,2],[3,4],[4,3],[4,5],[5,4]]; json.dump(d,open('$T/rig.json','w'))"
expect 2 "not infinitesimally bearing rigid" run --scenario-file "$T/rig.json" --out "$T/o2"
/usr/bin/python3 -c "
import json,sys; d=json.load(open('$T/good.json')); d['edges'].append([0,9]); json.dump(d,open('$T/edge.json','w'))"
expect 2 "field 'edges[16]': [0, 9]: expected two different agent indices in [0, 5]" run --scenario-file "$T/edge.json" --out "$T/o2"
expect 2 "scenario $T/missing.json" run --scenario-file "$T/missing.json" --out "$T/o2"
no_output "$T/o2"

# unwritable output folder (root ignores permissions: use a path under a regular file)
: > "$T/file"
expect 2 "--out '$T/file/sub': cannot create or write" run --scenario paper-1 --duration 0.1 --out "$T/file/sub"

# list and help succeed
"$HS" list > "$T/list" && grep -q paper-1 "$T/list" && grep -q paper-2 "$T/list" && { pass=$((pass + 1)); echo "ok   list"; } || { fail=$((fail + 1)); echo "FAIL list"; }
"$HS" --help > "$T/help" && grep -q -- "--scenario" "$T/help" && { pass=$((pass + 1)); echo "ok   --help"; } || { fail=$((fail + 1)); echo "FAIL --help"; }

/usr/bin/python3 -c "
import json; d=json.load(open('$T/good.json')); d.setdefault('params',{})['kL']=1; json.dump(d,open('$T/bad_param.json','w'))
d=json.load(open('$T/good.json')); d.setdefault('params',{}).update(E_lo=1e-4, E_hi=1e-4); json.dump(d,open('$T/bad_cross.json','w'))"
# the parameter table in host_sim/README.md is exactly what `host_sim params --markdown` prints
readme=$(dirname "$0")/../../host_sim/README.md
sed -n '/<!-- params-table/,/<!-- \/params-table/p' "$readme" | sed '1d;$d' > "$T/readme_params"
"$HS" params --markdown > "$T/params_md"
if [ -s "$T/params_md" ] && cmp -s "$T/readme_params" "$T/params_md"; then pass=$((pass + 1)); echo "ok   README parameter table"; else
    fail=$((fail + 1)); echo "FAIL README parameter table differs from host_sim params --markdown:"; diff "$T/readme_params" "$T/params_md" | head -5; fi
expect 2 "field 'params.kL': is not a parameter; expected one of: max_dt_us," run --scenario-file "$T/bad_param.json" --out "$T/o2"
expect 2 "field 'params.E_hi': value 0.0001 is rejected: E_hi must be above E_lo" run --scenario-file "$T/bad_cross.json" --out "$T/o2"

# a good short run writes exactly the three files
"$HS" run --scenario paper-1 --duration 0.2 --out "$T/o3" > "$T/o3.out" 2>&1
if [ "$(ls -A "$T/o3" | tr '\n' ' ')" = "summary.json timeseries.csv trajectories.csv " ]; then pass=$((pass + 1)); echo "ok   outputs"; else fail=$((fail + 1)); echo "FAIL outputs: $(ls -a "$T/o3")"; fi

. "$(dirname "$0")/test_cli_more.sh"

echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
