#!/usr/bin/env bash
# Makes the checkout's virtual environment VENV from the interpreter BASE (the
# python3 on PATH) and installs the Python side into it, never into BASE's own
# site-packages: first the build requirements of the project's packages (read
# from the [build-system] of their pyproject.toml; an editable build of the
# host extension rebuilds on import, so they must stay installed), then the
# packages themselves, editable, the host with the dev extra (tests, linters,
# peers of the benchmarks): arm/ (cdra-arm), protocol/ (cdra-protocol),
# host/ (cdra). Every third-party package comes from a declaration in a
# pyproject.toml: a dependency declared nowhere is missing here, and fails the
# tests.
# Idempotent: an existing environment of the same interpreter is kept, and pip
# skips what is already satisfied.
# Usage: tools/setup/python-install.sh BASE VENV
set -euo pipefail

base=$1
venv=$2
cd "$(dirname "$0")/../.."  # the repository root: arm/, protocol/, host/ are relative to it

# The version BASE reports; an environment made from another one is made anew
# (its compiled extension would not load).
want=$("$base" -c 'import sys; print("%d.%d.%d" % sys.version_info[:3])')
have=$("$venv/bin/python" -c 'import sys; print("%d.%d.%d" % sys.version_info[:3])' 2>/dev/null || true)
if [[ "$have" != "$want" ]]; then
  echo "venv: making $venv from $base (Python $want)"
  rm -rf "$venv"
  "$base" -m venv "$venv"
fi

python="$venv/bin/python"
pip=("$python" -m pip install --quiet --disable-pip-version-check)
build_requires=$("$python" -c 'import tomllib
requires = {}  # each requirement once, in the order met
for package in ("arm", "protocol", "host"):
    with open(f"{package}/pyproject.toml", "rb") as f:
        requires.update(dict.fromkeys(tomllib.load(f)["build-system"]["requires"]))
print("\n".join(requires))')
mapfile -t build_requires <<<"$build_requires"
echo "pip: ${build_requires[*]}"
"${pip[@]}" "${build_requires[@]}"
echo "pip: the arm, protocol and host packages (editable, the host with its dev extra)"
"${pip[@]}" --no-build-isolation -e arm -e protocol -e 'host[dev]'
