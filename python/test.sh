#!/usr/bin/env bash
# Builds the Python package railmodal into python/.venv and runs its tests.
#
#   python/test.sh [PYTEST-ARGS...]
#
# Needs the Rust toolchain and python3 (>= 3.9) with its venv module, and
# network access to PyPI the first time (maturin, pytest, numpy, hypothesis,
# scipy, pandas, matplotlib, mypy, dask, distributed). Without a usable
# python3 it says why in one line and exits 0: the Rust tests never need
# Python.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
venv="$here/.venv"

skip() {
    echo "python/test.sh: Python tests skipped: $1"
    exit 0
}

if [[ ! -x "$venv/bin/python" ]]; then
    command -v python3 >/dev/null 2>&1 || skip "python3 is not installed"
    python3 -c 'import sys; sys.exit(sys.version_info < (3, 9))' \
        || skip "python3 is $(python3 -c 'import platform; print(platform.python_version())'), railmodal needs 3.9 or newer"
    python3 -c 'import venv, ensurepip' >/dev/null 2>&1 \
        || skip "python3 has no venv/ensurepip module (on Debian and Ubuntu: apt install python3-venv)"
    python3 -m venv "$venv" || { rm -rf "$venv"; skip "python3 -m venv failed"; }
fi

python="$venv/bin/python"
# As if activated: maturin's build backend runs the `maturin` executable
# found on PATH.
export VIRTUAL_ENV="$venv"
export PATH="$venv/bin:$PATH"
pip=("$python" -m pip --quiet --disable-pip-version-check)

# Already-satisfied requirements are not fetched again. The test
# requirements (half a minute to fetch and unpack on a fresh clone) install
# while the wheel builds; only maturin is needed first.
"${pip[@]}" install 'maturin>=1.9.4,<2.0'
requirements_log="$(mktemp)"
trap 'rm -f "$requirements_log"' EXIT
"${pip[@]}" install pytest numpy hypothesis scipy pandas matplotlib mypy 'dask[dataframe]' distributed \
    >"$requirements_log" 2>&1 &
requirements=$!

# Build the wheel in the Rust tests' target directory and dev profile, whose
# dependencies are optimised (python/Cargo.toml, as the root's): faer and the
# rest are then compiled once for both test suites, not a second time in
# release for Python (on a fresh clone that second build took as long as the
# Rust tests' own). Then install it over any earlier build.
wheels="$root/target/python-wheel"
rm -rf "$wheels"
"$venv/bin/maturin" build --quiet --profile dev --target-dir "$root/target" --out "$wheels" \
    --manifest-path "$here/Cargo.toml"
if ! wait "$requirements"; then
    cat "$requirements_log" >&2
    echo "python/test.sh: installing the test requirements failed" >&2
    exit 1
fi
cat "$requirements_log"
"${pip[@]}" install --no-deps --force-reinstall "$wheels"/*.whl

# From the repository root, so that `import railmodal` finds the installed
# package rather than python/railmodal (which lacks the compiled module).
cd "$root"
"$python" -m pytest -q -p no:cacheprovider "$here/tests" "$@"
# The type stubs against the compiled module: every name, signature and
# default as the runtime has it.
"$python" -m mypy.stubtest railmodal
