#!/usr/bin/env bash
# Batch speed of the shipped emulator (docs/emulators.md §7 speed; the emulator issue asks for
# >= 1e4 heartbeats per second over a batch of 1000 queries): `heartemu query --samples` over 1000
# Latin-hypercube points of the held-out design's box (lumped_emulator_test.toml with samples = 1000,
# seed = 4242: the b1000.csv of the docs), at each thread count, every query from the case's initial
# state. Each thread count runs REPEATS times, the counts interleaved, so that a machine whose speed
# drifts (shared VMs move by +-40 % here) spreads the drift over all of them; printed: best and median
# beats/s and the ratio of the best to the best on one thread, measured in this run.
#
#   benchmarks/run_emulator_batch.sh [BUILD_DIR]   THREADS (default "1 2 4 ... nproc"), REPEATS (3),
#                                                  MODEL (default models/lumped_emulator.json)
set -euo pipefail

build_dir="${1:-build}"
heartemu="${build_dir}/apps/heartemu"
if [[ ! -x "${heartemu}" ]]; then
  echo "run_emulator_batch.sh: ${heartemu} not found; build it with cmake --build ${build_dir} --target heartemu" >&2
  exit 1
fi
root="$(cd "$(dirname "$0")/.." && pwd)"
model="${MODEL:-${root}/models/lumped_emulator.json}"
repeats="${REPEATS:-3}"
if [[ -z "${THREADS:-}" ]]; then
  THREADS="1"
  n=2
  while (( n <= $(nproc) )); do THREADS+=" ${n}"; n=$((n * 2)); done
  (( $(nproc) > 1 && ($(nproc) & ($(nproc) - 1)) != 0 )) && THREADS+=" $(nproc)"
fi
scratch="$(mktemp -d)"
trap 'rm -rf "${scratch}"' EXIT
sed -e 's|^case = .*|case = "'"${root}"'/cases/lumped/rdq20_E.toml"|' -e 's|^samples = .*|samples = 1000|' \
    -e 's|^seed = .*|seed = 4242|' "${root}/cases/designs/lumped_emulator_test.toml" > "${scratch}/b1000.toml"
"${heartemu}" design sample "${scratch}/b1000.toml" --out "${scratch}/b1000.csv"
echo "# $(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)), model ${model}"
declare -A runs
for ((r = 0; r < repeats; ++r)); do
  for t in ${THREADS}; do
    line="$("${heartemu}" query "${model}" --samples "${scratch}/b1000.csv" --threads "${t}" --out "${scratch}/q" 2>&1 |
            grep -o '[0-9]* heartbeats in [0-9.]* s on [0-9]* thread(s): [0-9.]* beats/s')"
    runs[${t}]+="$(echo "${line}" | grep -o '[0-9.]* beats/s' | cut -d' ' -f1) "
    echo "threads ${t}, run $((r + 1)): ${line}"
  done
done
python3 - "${THREADS}" "$(for t in ${THREADS}; do echo "${t}:${runs[${t}]}"; done)" <<'PY'
import statistics, sys
rows = dict((int(t), [float(v) for v in vs.split()]) for t, vs in (l.split(":") for l in sys.argv[2].splitlines()))
base = max(rows[min(rows)])
print(f"{'threads':>7} {'best beats/s':>13} {'median':>9} {'best/1 thread':>14}  >= 1e4")
for t in sorted(rows):
    best = max(rows[t])
    print(f"{t:>7} {best:>13.0f} {statistics.median(rows[t]):>9.0f} {best / base:>14.2f}  {'yes' if best >= 1e4 else 'no'}")
PY
