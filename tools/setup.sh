#!/usr/bin/env bash
# One-time setup on a fresh Debian/Ubuntu machine: Simbody (libsimbody-dev) for the multibody
# dynamics, and a Python venv (.venv) with OpenSim 4.6, used only as the test oracle.
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" != 0 ] && command -v sudo >/dev/null; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq libsimbody-dev pkg-config python3-venv >/dev/null
if [ "${HANDSIM_SKIP_ORACLE:-0}" != 1 ]; then
  [ -x .venv/bin/python ] || python3 -m venv .venv
  .venv/bin/pip install -q --upgrade pip >/dev/null
  .venv/bin/pip install -q "opensim==4.6" numpy
  .venv/bin/python -c "import opensim; print('OpenSim', opensim.__version__, 'ready in .venv')"
fi
