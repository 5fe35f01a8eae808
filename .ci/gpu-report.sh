#!/usr/bin/env bash
# The GPU figures in one call of the device tool, after `bash .ci/gpu-prep.sh` here:
#   run(command="bash .ci/gpu-report.sh", carry=[".gl", ".whl"], timeout_s=360)
# On the device machine (nvidia-smi present) it unpacks the GL loader packages from .gl/,
# installs the wheels from .whl/ into /tmp/site when python3 lacks them, and runs
# `python render.py bench --gpu-report` into $OUT (bench.json, bench.csv, bench.md,
# benchmark.md, bench_scatter.png, gpu.md, log.txt: seven files, the tool brings back eight).
# Arguments go to the benchmark: `--size 96x64 --gpu-sizes 96x64 --frames 2 --scenes default`
# is the dry run. Without nvidia-smi nothing is unpacked into /; PYTHON picks the interpreter.
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-out/gpu}
mkdir -p "$OUT"
PY=${PYTHON:-python3}

main() {
  if command -v nvidia-smi >/dev/null 2>&1; then
    nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.sm,clocks.max.sm --format=csv || true
    # the lent machines may lack the GL loaders; a machine that has them keeps its own
    have=$(ldconfig -p | grep -cE 'lib(EGL|GL)\.so\.1 ')
    if ls .gl/*.deb >/dev/null 2>&1 && [ "$have" -lt 2 ]; then
      for f in .gl/*.deb; do dpkg -x "$f" /; done
      ldconfig
    fi
    nv=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
    if [ -z "${__EGL_VENDOR_LIBRARY_FILENAMES:-}" ] && [ -f "$nv" ]; then
      export __EGL_VENDOR_LIBRARY_FILENAMES=$nv  # the driver's EGL vendor file sits outside glvnd's search path
    fi
    for d in /usr/local/nvidia/lib64 /usr/local/nvidia/lib; do  # the driver's libEGL_nvidia, if not in the cache
      [ -d "$d" ] && export LD_LIBRARY_PATH=$d${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
    done
    ldconfig -p | grep -E 'libEGL|libGL\.so' || echo "no libEGL/libGL in ldconfig"
  fi
  if ! "$PY" -c "import moderngl, glcontext, trimesh" 2>/dev/null; then
    if ! ls .whl/*.whl >/dev/null 2>&1; then
      echo "gpu-report: $PY lacks moderngl/glcontext/trimesh and there is no .whl/: run bash .ci/gpu-prep.sh here and carry .whl"
      return 2
    fi
    "$PY" -m pip install -q --no-index --no-deps --no-compile --no-cache-dir --upgrade --target /tmp/site .whl/*.whl || return 2
    export PYTHONPATH=/tmp/site${PYTHONPATH:+:$PYTHONPATH}
  fi
  export PYTHONPATH=$PWD${PYTHONPATH:+:$PYTHONPATH}  # the checkout's package, shaders and assets
  export PYTHONUNBUFFERED=1
  "$PY" -c "import moderngl, glcontext, numpy, PIL, trimesh; print('moderngl', moderngl.__version__, 'numpy', numpy.__version__)" || return 2
  timeout "${GPU_REPORT_TIMEOUT:-330}" "$PY" -m polarbump_gl bench --gpu-report --out "$OUT" "$@"
  rc=$?
  if [ $rc -ne 0 ]; then  # what the next try needs to know
    echo "gpu-report: exit $rc"
    ls -l /usr/share/glvnd/egl_vendor.d /usr/local/nvidia/share/glvnd/egl_vendor.d 2>&1
    ldconfig -p | grep -iE 'nvidia|libEGL|libGL' | head -20
  fi
  return $rc
}

main "$@" 2>&1 | tee "$OUT/log.txt"
