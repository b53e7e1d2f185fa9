#!/usr/bin/env bash
# Install eventwalk into ./.venv (Python 3.11+), with the Debian libraries for off-screen
# rendering (EGL) where apt-get is available. Without them everything but --video works.
# Versions come from constraints.txt (those the README's figures were measured with).
# EXTRAS: the extras to install (default dev; .ci/run uses dev,ray).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = "0" ]; then
  if ! ldconfig -p 2>/dev/null | grep -q libEGL.so.1; then
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
      libegl1 libegl-mesa0 libgl1-mesa-dri >/dev/null) \
      || echo "install: could not install libegl1 libegl-mesa0 libgl1-mesa-dri: videos disabled" >&2
  fi
else
  echo "install: not root or no apt-get: for videos install libegl1 libegl-mesa0 libgl1-mesa-dri" >&2
fi
[ -x .venv/bin/python ] || "$PY" -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
EXTRAS=${EXTRAS:-dev}
.venv/bin/python -m pip install -q -c constraints.txt -e ".[${EXTRAS}]"
echo "install: eventwalk installed in .venv (extras ${EXTRAS}, versions of constraints.txt)"
