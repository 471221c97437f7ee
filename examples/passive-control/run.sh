#!/usr/bin/env bash
# The passive-control study (docs/simulate.md, "The passive-control study"): each sample spacecraft flies several
# orbits in its regime under every disturbance torque, and summarize.py sets the pointing accuracy reached beside
# the design table's claims (spin ~1 deg, aerodynamic ~5 deg, dual spin ~0.1 deg, gravity gradient ~5 deg,
# magnetic ~1 deg), with the torques that limit it.
#
#   examples/passive-control/run.sh [OUT_DIR]      (default: examples/passive-control/out; about 2 min on 2 cores)
#
# Needs the facetray binary (bash scripts/run.sh or scripts/test.sh builds it; FACETRAY=path overrides) and
# /usr/bin/python3 for the summary (standard library only). Writes OUT_DIR/results.md, results.csv and one PNG per run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
ft="${FACETRAY:-$root/build/bin/facetray}"
out="$(realpath -m "${1:-$here/out}")"
[[ -x "$ft" ]] || { echo "run.sh: no facetray binary at $ft (build it: bash scripts/run.sh)" >&2; exit 2; }
mkdir -p "$out"
cd "$out"

epoch=2026-03-20T00:00:00
table() {  # NAME EXTRA-BUILD-OPTIONS...: the sample and its 5 deg table, once
  local name="$1"; shift
  [[ -f "sample-$name/sample-$name.toml" ]] || "$ft" sample "$name" --out "sample-$name" >/dev/null
  [[ -f "$name.exr" ]] || "$ft" build "sample-$name/sample-$name.toml" --step 5 --quiet "$@" --out "$name.exr"
}
run() {  # LABEL NAME MODEL ARGS...: one simulate run, its CSV, plot and JSON summary
  local label="$1" name="$2" model="$3"; shift 3
  echo "passive-control: $label"
  "$ft" simulate "$name.exr" --model "$model" --epoch "$epoch" --quiet --json \
      --out "$label.csv" --plot "$label.png" "$@" >"$label.json"
}

# Every craft is released on its reference attitude with the reference's rate (an ideal capture, no release
# transient): the errors are what the disturbance torques do over five orbits. No damper of any kind is modelled.
# Spin: 5 rpm about the major axis (z), axis inertially fixed.
table spinner
run spin spinner sample-spinner/sample-spinner.toml --orbit alt=600,i=51.6 --duration 5orbits --step 10s \
    --torques srp,drag,gg,mag --initial-attitude inertial:q=1,0,0,0 --initial-rate 0,0,0.5236 \
    --pointing-axis +z
# Aerodynamic: the shuttlecock on the relative wind at 350 km, with its rate derivatives (damping).
table shuttlecock --rate-derivatives
run aerodynamic shuttlecock sample-shuttlecock/sample-shuttlecock.toml --orbit alt=350,i=51.6 --duration 5orbits \
    --step 10s --torques srp,drag,gg,mag --initial-attitude velocity:axis=+x --pointing-axis +x
# Dual spin: a 20 N m s wheel along z, the platform despun (at rest in ECI), z along the orbit normal.
table dual-spinner
run dual-spin dual-spinner sample-dual-spinner/sample-dual-spinner.toml --orbit alt=700,i=0 --duration 5orbits \
    --step 10s --torques srp,drag,gg,mag --initial-attitude inertial:q=1,0,0,0 --pointing-axis +z
# Gravity gradient: the boom released on nadir with the orbit rate at 700 km.
table gg-boom
run gravity-gradient gg-boom sample-gg-boom/sample-gg-boom.toml --orbit alt=700,i=51.6 --duration 5orbits \
    --step 10s --torques srp,drag,gg,mag --initial-attitude nadir --pointing-axis +z
# Magnetic: the spinner's drum, despun, with a 20 A m^2 bar magnet along z, released at rest with the magnet on the
# local field (found from a first instant at nadir) in a 600 km polar orbit. No hysteresis damper is modelled.
sed 's/^\[mass\].*/&\nresidual_dipole = [0.0, 0.0, 20.0]   # A m^2: a bar magnet (the passive-control study)/' \
    sample-spinner/sample-spinner.toml >sample-spinner/magnet.toml
"$ft" simulate spinner.exr --model sample-spinner/magnet.toml --epoch "$epoch" --quiet --orbit alt=600,i=90 \
    --duration 1s --step 1s --torques mag --initial-attitude nadir --out magnet-start.csv >/dev/null
q_field="$(/usr/bin/python3 - <<'PY'
import csv, math
r = next(csv.DictReader(open("magnet-start.csv")))
q = [float(r[k]) for k in ("q_w", "q_x", "q_y", "q_z")]
b = [float(r[k]) for k in ("b_x_T", "b_y_T", "b_z_T")]
n = math.sqrt(sum(x * x for x in b)); b = [x / n for x in b]
# The turn about z x b by acos(z . b) takes body z onto the field: q_new = q (x) q_turn (R(q) is body to ECI).
axis = [-b[1], b[0], 0.0]; s = math.sqrt(axis[0] ** 2 + axis[1] ** 2); angle = math.acos(max(-1.0, min(1.0, b[2])))
t = [math.cos(angle / 2)] + [math.sin(angle / 2) * a / s for a in axis] if s > 0 else [1.0, 0.0, 0.0, 0.0]
w1, x1, y1, z1 = q; w2, x2, y2, z2 = t
print(",".join("%.15g" % v for v in (w1*w2 - x1*x2 - y1*y2 - z1*z2, w1*x2 + x1*w2 + y1*z2 - z1*y2,
                                      w1*y2 - x1*z2 + y1*w2 + z1*x2, w1*z2 + x1*y2 - y1*x2 + z1*w2)))
PY
)"
run magnetic spinner sample-spinner/magnet.toml --orbit alt=600,i=90 --duration 5orbits --step 10s \
    --torques srp,drag,gg,mag --initial-attitude "inertial:q=$q_field" --pointing-axis +z
# Active by SRP (no design-table claim): the CubeSail's RCD law in GEO, released 10 deg off the Sun at rest.
table cubesail --basis
run rcd cubesail sample-cubesail/sample-cubesail.toml --orbit alt=35786 --duration 2d --step 60s \
    --torques srp,gg,mag --initial-attitude sun:axis=+x --initial-offset 0,10,-8 --initial-rate 0,0,0 \
    --control rcd:sample-cubesail/cubesail-rcd.toml --pointing-axis +x --settle 0.25d

/usr/bin/python3 "$here/summarize.py" "$out"
echo "passive-control: wrote $out/results.md"
