#!/usr/bin/env bash
# Training speed of `heartemu train` (docs/benchmarks.md, "run_train.sh"): the first Adam stage of the
# shipped spec (models/lumped_emulator.train.toml; ITERATIONS Adam iterations, no L-BFGS, no biomarker
# term, no closed-loop fit) with the LV at the shipped hidden width 16 and at 24, each run twice in this
# script: with glibc's default heap (HEARTEMU_GLIBC_MALLOC_DEFAULTS=1: freed tensors go back to the
# kernel and are faulted in again, core/heap_reuse.hpp) as the baseline, and as `heartemu train` runs.
#
#   benchmarks/run_train.sh [BUILD_DIR]    ITERATIONS (default 40), THREADS (default 2),
#                                          DATASET (default: the training design, snapshotted here, ~1 min)
set -euo pipefail

build_dir="${1:-build}"
iterations="${ITERATIONS:-40}"
threads="${THREADS:-2}"
heartemu="${build_dir}/apps/heartemu"
if [[ ! -x "${heartemu}" ]]; then
  echo "run_train.sh: ${heartemu} not found; build it with cmake --build ${build_dir} --target heartemu" >&2
  exit 1
fi
root="$(cd "$(dirname "$0")/.." && pwd)"
scratch="$(mktemp -d)"
trap 'rm -rf "${scratch}"' EXIT
dataset="${DATASET:-}"
if [[ -z "${dataset}" ]]; then
  dataset="${scratch}/train"
  "${heartemu}" snapshots "${root}/cases/designs/lumped_emulator_train.toml" --out "${dataset}" -q > /dev/null
fi
for width in 16 24; do
  python3 - "${root}/models/lumped_emulator.train.toml" "${scratch}/h${width}.toml" "${iterations}" "${threads}" "${width}" <<'PY'
import re, sys
src, dst, iterations, threads, width = sys.argv[1:]
s = open(src).read()
for key, value in [("adam_iterations", iterations), ("lbfgs_iterations", "0"), ("biomarker_weight", "0.0"),
                   ("closed_loop_fit_iterations", "0"), ("checkpoint_every", "0"), ("threads", threads)]:
    s, n = re.subn(rf"(?m)^{key} = \S+", f"{key} = {value}", s)
    assert n == 1, key
s = s.replace("[chambers.LV]\n", f"[chambers.LV]\nhidden = {width}\n", 1)
open(dst, "w").write(s)
PY
done

measure() {  # "wall-seconds system-seconds" of one training run; $1 = 1 for glibc's default heap
  python3 - "$@" <<'PY'
import os, resource, subprocess, sys, time
defaults, cmd = sys.argv[1], sys.argv[2:]
env = dict(os.environ)
if defaults == "1":
    env["HEARTEMU_GLIBC_MALLOC_DEFAULTS"] = "1"
t0 = time.perf_counter()
subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
wall = time.perf_counter() - t0
print(f"{wall:.1f} {resource.getrusage(resource.RUSAGE_CHILDREN).ru_stime:.1f}")
PY
}
echo "heartemu train, first Adam stage of models/lumped_emulator.train.toml: ${iterations} iterations on ${threads} thread(s)"
printf "%-22s %-26s %9s %9s %9s\n" "LV hidden width" "heap" "wall (s)" "sys (s)" "speedup"
printf "%-22s %-26s %9s %9s %9s\n" "---------------" "----" "--------" "-------" "-------"
for width in 16 24; do
  read -r base_wall base_sys < <(measure 1 "${heartemu}" train "${scratch}/h${width}.toml" --data "${dataset}" --out "${scratch}/m${width}a.json")
  read -r wall sys < <(measure 0 "${heartemu}" train "${scratch}/h${width}.toml" --data "${dataset}" --out "${scratch}/m${width}b.json")
  printf "%-22s %-26s %9s %9s %9s\n" "${width}" "glibc defaults (baseline)" "${base_wall}" "${base_sys}" "1.00"
  printf "%-22s %-26s %9s %9s %9s\n" "${width}" "kept for reuse" "${wall}" "${sys}" \
    "$(python3 -c "print(f'{${base_wall} / ${wall}:.2f}')")"
  cmp -s <(grep -v 'wall_seconds"\|"created"' "${scratch}/m${width}a.json") \
    <(grep -v 'wall_seconds"\|"created"' "${scratch}/m${width}b.json") \
    || echo "  note: the two models differ beyond their timing fields"
done
echo "host: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) (other processes share the cores)"
