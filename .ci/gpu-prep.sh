#!/usr/bin/env bash
# Here, once before the device call that .ci/gpu-report.sh is: the GL loader packages into .gl/
# and the wheels the device machine lacks into .whl/. That machine reaches no registry; both
# folders are git-ignored and travel as the call's `carry`. Its python3 is 3.12 with numpy and
# Pillow (the device tool's KINDS.md); moderngl, glcontext and trimesh travel, pinned here.
set -euo pipefail
cd "$(dirname "$0")/.."
WHEELS=(moderngl==5.13.0 glcontext==3.1.0 trimesh==5.2.5)
rm -rf .gl .whl
mkdir -p .gl .whl /tmp/amd64/partial
o=(-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/amd64)
apt-get "${o[@]}" update -qq
(cd .gl && apt-get "${o[@]}" download libegl1 libglvnd0 libopengl0 libgl1 libglx0 libgles2)
platforms=()
for p in manylinux_2_28_x86_64 manylinux_2_27_x86_64 manylinux_2_17_x86_64 manylinux2014_x86_64 manylinux1_x86_64; do
  platforms+=(--platform "$p")
done
python3 -m pip download -q --no-deps --only-binary=:all: --python-version 3.12 --implementation cp \
  "${platforms[@]}" -d .whl "${WHEELS[@]}"
ls .gl .whl
du -sh .gl .whl
