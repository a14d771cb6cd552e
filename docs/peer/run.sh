#!/usr/bin/env bash
# The peer comparison of docs/performance.md: installs RotorPy (pinned) from PyPI into a scratch
# virtualenv (nothing is vendored), flies its SE3Control + Multirotor along the same 10 s circle
# as aerobat's `sim/flight_10s_csv/dynamic` benchmark (docs/peer/rotorpy_flight.py), runs that
# benchmark, and prints the ratio. Results: $CARGO_TARGET_DIR/peer/rotorpy.json (default
# target/peer/), which `cargo xtask bench` renders into docs/performance.md.
#
# Usage: docs/peer/run.sh            (or `cargo xtask bench --peer`, which runs it first)
# Environment: AEROBAT_PEER_VENV (default /tmp/aerobat-peer-venv), PEER_REPEATS (default 2),
#              PYTHON (default python3), CARGO_TARGET_DIR.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
venv=${AEROBAT_PEER_VENV:-/tmp/aerobat-peer-venv}
target=${CARGO_TARGET_DIR:-$root/target}
out="$target/peer"
python=${PYTHON:-python3}
mkdir -p "$out"

if [ ! -x "$venv/bin/python" ]; then
    echo "peer: creating virtualenv $venv" >&2
    "$python" -m venv "$venv"
fi
echo "peer: pip install rotorpy==3.0.0 (PyPI)" >&2
"$venv/bin/pip" install --quiet --disable-pip-version-check "rotorpy==3.0.0"

echo "peer: RotorPy flights (about 2 minutes)" >&2
"$venv/bin/python" "$root/docs/peer/rotorpy_flight.py" \
    --out "$out/rotorpy.json" --csv-dir "$out" --repeats "${PEER_REPEATS:-2}" >/dev/null

echo "peer: aerobat's matching benchmark" >&2
(cd "$root" && CRITERION_HOME="$target/criterion" cargo bench -p aerobat-sim --bench sim -- \
    'sim/flight_10s_(csv|sampled)/dynamic$')

"$venv/bin/python" - "$out/rotorpy.json" "$target/criterion" <<'PY'
import json, os, sys
peer = json.load(open(sys.argv[1]))
def median_ns(bench_id):
    # Criterion names directories after sanitized ids; find the one whose full_id matches.
    for d, _, files in os.walk(sys.argv[2]):
        if os.path.basename(d) == "new" and "benchmark.json" in files:
            if json.load(open(os.path.join(d, "benchmark.json")))["full_id"] == bench_id:
                return json.load(open(os.path.join(d, "estimates.json")))["median"]["point_estimate"]
    sys.exit(f"peer: no criterion result for {bench_id}")
ours = median_ns("sim/flight_10s_csv/dynamic")
sim = median_ns("sim/flight_10s_sampled/dynamic")
print(json.dumps({
    "rotorpy_version": peer["rotorpy"],
    "rotorpy_1khz_total_s": peer["rotorpy_1khz_total_s"],
    "rotorpy_100hz_total_s": peer["rotorpy_100hz_total_s"],
    "aerobat_1khz_csv_s": ours * 1e-9,
    "aerobat_1khz_sim_s": sim * 1e-9,
    "ratio_same_rate": peer["rotorpy_1khz_total_s"] / (ours * 1e-9),
    "ratio_vs_rotorpy_default_100hz": peer["rotorpy_100hz_total_s"] / (ours * 1e-9),
}, indent=1))
PY
