#!/usr/bin/env bash
# Sets up ddpg-suite on a fresh Debian/Ubuntu machine: a virtual environment in .venv with the
# CPU build of PyTorch (installed first, so that no resolver pulls a multi-GB CUDA build), the
# package with its test tools, and the Debian packages for headless OpenGL when they are missing.
# Re-running it is cheap: every step checks whether it is already done.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}
VENV=${VENV:-.venv}
# The CPU build of torch. Where a local wheel of it exists (pip's find-links) this takes it;
# elsewhere PyPI has no "+cpu" build and the step falls back to PyTorch's own CPU index.
TORCH_SPEC=${TORCH_SPEC:-torch==2.13.0+cpu}
TORCH_CPU_INDEX=${TORCH_CPU_INDEX:-https://download.pytorch.org/whl/cpu}
GL_PACKAGES="libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libopengl0 libosmesa6"

say() { printf '\033[1m[setup]\033[0m %s\n' "$*"; }

"$PYTHON" - <<'PY' || { echo "ddpg-suite needs Python >= 3.10 (set PYTHON=...)" >&2; exit 1; }
import sys
sys.exit(0 if sys.version_info >= (3, 10) else 1)
PY

if [[ ! -x "$VENV/bin/python" ]]; then
  say "creating virtual environment $VENV"
  "$PYTHON" -m venv "$VENV"
fi
PIP=("$VENV/bin/python" -m pip --disable-pip-version-check -q)

if ! "$VENV/bin/python" -c "import torch" 2>/dev/null; then
  say "installing the CPU build of PyTorch ($TORCH_SPEC) before anything else"
  if ! "${PIP[@]}" install "$TORCH_SPEC" 2>/dev/null; then
    say "no local $TORCH_SPEC; trying PyTorch's CPU index ($TORCH_CPU_INDEX)"
    if ! "${PIP[@]}" install "${TORCH_SPEC%+cpu}" --index-url "$TORCH_CPU_INDEX"; then
      echo "Could not install a CPU build of torch. Install one into $VENV yourself, then" \
        "re-run this script (any torch >= 2.3 works)." >&2
      exit 1
    fi
  fi
fi

say "installing ddpg-suite (editable) with its test tools, at the versions of constraints.txt"
# constraints.txt pins the simulators and learning libraries to the versions that produced the
# committed results (a fresh resolve would take newer releases than those runs recorded).
"${PIP[@]}" install -e ".[test]" -c constraints.txt

gl_ok() {
  "$VENV/bin/python" -c "
from ddpg_envs.mujoco.gl_backend import egl_works, osmesa_works
raise SystemExit(0 if egl_works() or osmesa_works() else 1)"
}

if gl_ok; then
  say "headless OpenGL works"
else
  say "no headless OpenGL (EGL or OSMesa) found; installing: $GL_PACKAGES"
  SUDO=()
  if [[ $(id -u) -ne 0 ]]; then
    if sudo -n true 2>/dev/null; then SUDO=(sudo); else SUDO=(none); fi
  fi
  if [[ ${SUDO[0]:-} == none ]] || ! command -v apt-get >/dev/null; then
    echo "WARNING: cannot install Debian packages here (need root or sudo, and apt-get)." \
      "Rendering will raise an error until you run:" \
      "sudo apt-get install -y $GL_PACKAGES" >&2
  else
    export DEBIAN_FRONTEND=noninteractive
    "${SUDO[@]}" apt-get update -qq
    # shellcheck disable=SC2086
    "${SUDO[@]}" apt-get install -y -qq --no-install-recommends $GL_PACKAGES >/dev/null
    gl_ok && say "headless OpenGL works" || echo "WARNING: headless OpenGL still fails" >&2
  fi
fi
say "done: activate with 'source $VENV/bin/activate'"
