#!/usr/bin/env bash
# The GPU check of docs/performance.md ("The GPU path"), one script of under 5 minutes on a GPU machine:
# bench/step.py at the paper size (dp = 0.004, ~137,000 particles) and at ~1M particles (dp = 0.0015) on
# cuda and on the CPU in the same run, then the paper's box in waves for 300 steps on cuda (its
# summary.json gives the wall time). Each part has its own time limit, so one that hangs or runs out of
# memory still leaves the others' figures. Figures go to $OUT (default renders/device/), one file each.
#
#     bash bench/device.sh                 # on the GPU machine, from the repository root
#     QUICK=1 bash bench/device.sh         # the same steps at coarse spacings: checks the script on a CPU
#
# Python: .venv if it has taichi, else python3 if it has the dependencies (the package from this tree),
# else a new .venv installed from pyproject.toml (needs the network or a wheel cache).
set -u
cd "$(dirname "$0")/.."
OUT=${OUT:-renders/device}
mkdir -p "$OUT"
if [ -x .venv/bin/python ] && .venv/bin/python -c "import taichi" 2>/dev/null; then
    PY=.venv/bin/python
elif python3 -c "import taichi, numpy, yaml, pydantic, imageio, matplotlib" 2>/dev/null; then
    PY=python3
else
    python3 -m venv .venv && .venv/bin/python -m pip install --quiet -e . && PY=.venv/bin/python || exit 1
fi
export PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}"
CORES=$(nproc)
if [ "${QUICK:-0}" = 1 ]; then PAPER=0.02; MILLION=0.01; STEPS=3; END=0.012; CASE=0.01; else
    PAPER=0.004; MILLION=0.0015; STEPS=20; END=0.12; CASE=0.004; fi

{ date -u; nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>&1 | head -3;
  lscpu 2>/dev/null | grep -m1 "Model name"; echo "cores: $CORES"; git rev-parse --short HEAD 2>/dev/null;
  $PY -c "import taichi; print('taichi', taichi.__version__)"; } > "$OUT/machine.txt" 2>&1
cat "$OUT/machine.txt"

part() {   # part NAME LIMIT_S COMMAND...: run, keep its output in $OUT/NAME.txt, print its last lines
    local name=$1 limit=$2; shift 2
    echo "== $name"
    timeout "$limit" "$@" > "$OUT/$name.txt" 2>&1
    echo "exit $?" >> "$OUT/$name.txt"
    grep -E "^arch|^particles|^total|model.step|a step by the wall|exit" "$OUT/$name.txt"
}

part paper_cuda_multigrid 80 $PY bench/step.py --arch cuda --spacing $PAPER --steps $STEPS --preconditioner multigrid
part paper_cuda_jacobi 50 $PY bench/step.py --arch cuda --spacing $PAPER --steps $STEPS --preconditioner jacobi
part paper_cpu_multigrid 50 $PY bench/step.py --arch cpu --threads "$CORES" --spacing $PAPER --steps $STEPS \
    --preconditioner multigrid
part million_cuda_multigrid 60 $PY bench/step.py --arch cuda --spacing $MILLION --steps 5 --preconditioner multigrid
part million_cpu_multigrid 60 $PY bench/step.py --arch cpu --threads "$CORES" --spacing $MILLION --steps 3 \
    --preconditioner multigrid
echo "== paper case, 300 steps on cuda"
timeout 60 $PY -m taichi_mps run scenes/box_in_waves.yaml --arch cuda --no-frames --quiet --set time.end=$END \
    --set discretisation.spacing=$CASE --out "$OUT/paper_case" --overwrite > "$OUT/paper_case.txt" 2>&1
echo "exit $?" >> "$OUT/paper_case.txt"
$PY -c "
import json, sys
s = json.load(open('$OUT/paper_case/summary.json'))
p = s['provenance']
print(f\"paper case: {p['arch']}, loops {p['loops']}, {s['particles']['total']} particles, {s['steps_run']} steps in \"
      f\"{s['wall_time_s']:.1f} s ({s['wall_time_s'] / max(1, s['steps_run']) * 1e3:.1f} ms a step, compile included), \"
      f\"CG {s['cg_iterations_mean']:.1f} iterations a step\")
" 2>&1 | tee -a "$OUT/paper_case.txt"
