#!/usr/bin/env bash
# make bench-peers: the stack against peers on the same clouds and scans (small_gicp and kiss-icp
# from PyPI, laser_geometry from Debian), interleaved in rounds; one table of peer/stack time
# ratios with accuracy columns on stdout and in build/bench/peers.md. Not a test, not in CI.
# The peers live in a venv (build/peers-venv, made by Debian's python3 with its site packages for
# numpy); pinned versions, installed once. Arguments go to tools/bench_peers.py (--rounds N).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/build/peers-venv"
pins=(small_gicp==1.0.1 kiss-icp==1.3.0)
stamp="$venv/.bench_peers_pins"

if [ ! -x "$root/devel/lib/asv_map_maintenance/bench_asv_map_maintenance" ]; then
  echo "bench-peers: the stack's benchmarks are not built (run make build first)" >&2
  exit 1
fi
if ! /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
  echo "bench-peers: /usr/bin/python3 has no numpy (Debian: python3-numpy, make deps)" >&2
  exit 1
fi
if [ ! -x "$venv/bin/python" ]; then
  echo "bench-peers: creating $venv"
  /usr/bin/python3 -m venv --system-site-packages "$venv" || {
    echo "bench-peers: cannot create the venv $venv (Debian: python3-venv)" >&2
    exit 1
  }
fi
if [ "$(cat "$stamp" 2>/dev/null || true)" != "${pins[*]}" ]; then
  echo "bench-peers: installing ${pins[*]} into $venv"
  "$venv/bin/python" -m pip install --disable-pip-version-check "${pins[@]}" || {
    echo "bench-peers: pip could not install ${pins[*]} into $venv (no network or PyPI?)" >&2
    exit 1
  }
  echo "${pins[*]}" >"$stamp"
fi
exec "$venv/bin/python" "$root/tools/bench_peers.py" --root "$root" "$@"
