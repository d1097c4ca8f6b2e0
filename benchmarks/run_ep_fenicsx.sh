#!/usr/bin/env bash
# Side-by-side monodomain cost: heartemu's ep_benchmark against the same Niederer slab problem in FEniCSx
# (benchmarks/fenicsx/monodomain_slab.py: P1, IMEX BDF1 + ICI, TTP06 epi Rush-Larsen at every node,
# CG + hypre BoomerAMG rtol 1e-9), on the same mesh, dt and number of steps, in the same run.
#
#   benchmarks/run_ep_fenicsx.sh [BUILD_DIR]          # BUILD_DIR default "build" (needs ep_benchmark)
#   DX=0.2 DT=0.01 STEPS=100 RANKS="1 2" AT=1 benchmarks/run_ep_fenicsx.sh build
#
# - Installs Debian's python3-dolfinx (0.5.2) with apt when `import dolfinx` fails (idempotent; needs root
#   or sudo). scripts/setup.sh does NOT install it: only this benchmark needs it.
# - For each rank count in RANKS (1 runs without mpirun; more with mpirun --allow-run-as-root --oversubscribe)
#   prints heartemu's and FEniCSx's ms per step (reaction / diffusion split, CG iterations) and the ratio.
# - AT=1 (default): also the activation times P1 ... P9 of both codes at dx AT_DX (0.5 mm) and dt AT_DT
#   (0.05 ms) to 70 ms (heartemu through `heartemu run`, when BUILD_DIR/apps/heartemu exists).
# Docs: docs/models/electrophysiology.md §6, docs/benchmarks.md.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
DX="${DX:-0.2}"
DT="${DT:-0.01}"
STEPS="${STEPS:-100}"
RANKS="${RANKS:-1 2}"
AT="${AT:-1}"
AT_DX="${AT_DX:-0.5}"
AT_DT="${AT_DT:-0.05}"
PY=/usr/bin/python3
BENCH="$BUILD/benchmarks/ep_benchmark"
[[ -x "$BENCH" ]] || { echo "run_ep_fenicsx.sh: $BENCH not built (cmake --build $BUILD --target ep_benchmark)" >&2; exit 1; }

if ! "$PY" -c "import dolfinx" 2>/dev/null; then
  echo "run_ep_fenicsx.sh: installing python3-dolfinx (Debian) ..."
  SUDO=""
  [[ "$(id -u)" -eq 0 ]] || SUDO="sudo"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends python3-dolfinx >/dev/null
fi
"$PY" -c "import dolfinx; print('dolfinx', dolfinx.__version__)"

launcher() {  # ranks -> command prefix
  if [[ "$1" -eq 1 ]]; then echo ""; else echo "mpirun --allow-run-as-root --oversubscribe -n $1"; fi
}
LOG="$(mktemp -d)"
trap 'rm -rf "$LOG"' EXIT

echo "Niederer slab dx $DX mm, dt $DT ms, $STEPS steps from t = 0 (stimulus included); set-up excluded"
printf '%-6s %-9s %10s %10s %12s %12s %9s %9s\n' ranks code setup_s ms/step reaction_ms diffusion_ms its/step ratio
for r in $RANKS; do
  if [[ "$r" -gt 1 ]] && ! command -v mpirun > /dev/null; then
    echo "$r ranks: no mpirun here (skipped)"
    continue
  fi
  L="$(launcher "$r")"
  # shellcheck disable=SC2086
  $L "$BENCH" --dx "$DX" --dt "$DT" --steps "$STEPS" --pc hypre --no-eikonal > "$LOG/he_$r.txt"
  # shellcheck disable=SC2086
  $L "$PY" benchmarks/fenicsx/monodomain_slab.py --dx "$DX" --dt "$DT" --steps "$STEPS" > "$LOG/fx_$r.txt" 2>"$LOG/fx_$r.err" \
    || { cat "$LOG/fx_$r.err" >&2; exit 1; }
  read -r he_setup he_ms he_rx he_df he_its < <(awk '$1 ~ /^(hypre|gamg)$/ {print $2, $3, $5, $6, $7}' "$LOG/he_$r.txt")
  fx() { awk -v k="$1" '$1 == k {print $2}' "$LOG/fx_$r.txt"; }
  fx_ms="$(fx ms_per_step)"
  ratio="$(awk -v a="$fx_ms" -v b="$he_ms" 'BEGIN {printf "%.2f", a / b}')"
  printf '%-6s %-9s %10s %10s %12s %12s %9s %9s\n' "$r" heartemu "$he_setup" "$he_ms" "$he_rx" "$he_df" "$he_its" 1.00
  printf '%-6s %-9s %10s %10s %12s %12s %9s %9s\n' "$r" fenicsx "$(fx setup_s)" "$fx_ms" "$(fx reaction_ms_per_step)" \
    "$(fx diffusion_ms_per_step)" "$(fx cg_its_per_step)" "$ratio"
  head -1 "$LOG/he_$r.txt" | sed 's/^/  # /'
  head -1 "$LOG/fx_$r.txt" | sed 's/^/  # /'
done
echo "ratio = FEniCSx ms/step / heartemu ms/step (> 1: heartemu faster)"

if [[ "$AT" == "1" ]]; then
  echo
  echo "Activation times [ms] at dx $AT_DX mm, dt $AT_DT ms (first crossing of 0 mV), 1 rank:"
  "$PY" benchmarks/fenicsx/monodomain_slab.py --dx "$AT_DX" --dt "$AT_DT" --t-end 70 > "$LOG/fx_at.txt" 2>/dev/null
  echo "  fenicsx : $(awk '$1 == "AT" {$1 = ""; print}' "$LOG/fx_at.txt")"
  if [[ -x "$BUILD/apps/heartemu" ]]; then
    "$BUILD/apps/heartemu" run cases/benchmarks/niederer2011.toml --set mesh.h="$AT_DX" --set ep.dt="$AT_DT" \
      --set ep.output.fields=false --out "$LOG/he_at" > /dev/null
    echo "  heartemu: $("$PY" -c "
import json, sys
b = json.load(open(sys.argv[1]))
b = b.get('biomarkers', b)
def val(k):
    v = b[k]
    return v['value'] if isinstance(v, dict) else v
print(' '.join('P%d=%.3f' % (i, val('AT_P%d' % i)) for i in range(1, 10)))
" "$LOG/he_at/biomarkers.json")"
  else
    echo "  heartemu: $BUILD/apps/heartemu not built (skipped)"
  fi
fi
