#!/usr/bin/env bash
# Make (or reuse) the project's virtual environment at .venv with Python >= 3.12.
# A second run reuses the venv: it reinstalls only when pyproject.toml changed.
# Also installs Graphviz's `dot` with apt when it is missing and apt is usable.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

is_py312() { "$@" -c 'import sys; sys.exit(0 if sys.version_info[:2] >= (3, 12) else 1)' >/dev/null 2>&1; }

find_python() {
  local candidate
  for candidate in python3.12 python3.13 python3; do
    if command -v "$candidate" >/dev/null 2>&1 && is_py312 "$candidate"; then
      echo "$candidate"; return 0
    fi
    # pyenv installs 3.12 without making it the default; PYENV_VERSION selects it through the shim.
    if command -v "$candidate" >/dev/null 2>&1 && PYENV_VERSION=3.12 is_py312 "$candidate"; then
      echo "PYENV_VERSION=3.12 $candidate"; return 0
    fi
  done
  return 1
}

if [ ! -x .venv/bin/python ] || ! is_py312 .venv/bin/python; then
  if ! py="$(find_python)"; then
    echo "setup: no Python >= 3.12 found (tried python3.12, python3.13, python3, also with PYENV_VERSION=3.12)." >&2
    echo "setup: install Python 3.12 (e.g. 'pyenv install 3.12') and run again." >&2
    exit 1
  fi
  echo "setup: creating .venv with: $py"
  rm -rf .venv
  env $py -m venv .venv
fi

stamp=".venv/.drake_ferl-installed"
extras="dev,ray,onnx,mujoco"  # the tests start a real local Ray instance (montecarlo
                              # --backend ray), check the ONNX export with onnxruntime and
                              # the generated MuJoCo model against Drake's plant
want="$(sha256sum pyproject.toml | cut -d' ' -f1) $extras"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
  echo "setup: .venv is up to date (pyproject.toml unchanged); skipping install"
else
  echo "setup: installing drake_ferl and its dependencies into .venv (first time: a few minutes)"
  .venv/bin/python -m pip install --quiet --upgrade pip
  .venv/bin/python -m pip install --quiet -e ".[$extras]"
  echo "$want" > "$stamp"
fi

if ! command -v dot >/dev/null 2>&1; then
  if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    echo "setup: installing graphviz (for the diagram SVG)"
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq graphviz >/dev/null) \
      || echo "setup: could not install graphviz; the diagram command will write DOT only" >&2
  else
    echo "setup: graphviz 'dot' missing and apt unavailable; the diagram command will write DOT only" >&2
  fi
fi
