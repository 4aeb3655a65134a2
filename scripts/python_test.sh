#!/usr/bin/env bash
# Builds and installs the Python package (python/) into a virtual environment and runs its
# pytest tests against the walkcompass command.
#   scripts/python_test.sh [BUILD_DIR [CLI]]     defaults: build-python, build/walkcompass
# The venv (BUILD_DIR/venv) sees Debian's numpy, pandas, pytest and distributed
# (--system-site-packages); pip builds offline (--no-build-isolation, Debian's setuptools and
# pybind11). Uses Debian's interpreter /usr/bin/python3 whatever python3 is first on PATH.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-python}
cli=${2:-build/walkcompass}
python=${WALKCOMPASS_PYTHON:-/usr/bin/python3}
[[ -x $cli ]] || { echo "python_test.sh: $cli not found: build the command first" >&2; exit 2; }
cli=$(realpath "$cli")
mkdir -p "$build"
build=$(realpath "$build")
[[ -x $build/venv/bin/python ]] || "$python" -m venv --system-site-packages "$build/venv"
WALKCOMPASS_BUILD_DIR=$build/cmake CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)} \
  "$build/venv/bin/python" -m pip install --no-build-isolation --no-index --no-deps --quiet ./python
# From outside the source tree, so that the installed package is the one tested.
(cd "$build" && WALKCOMPASS_CLI=$cli venv/bin/python -m pytest -q -p no:cacheprovider \
  "$OLDPWD/python/tests")
