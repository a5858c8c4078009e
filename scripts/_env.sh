# Sourced by scripts/lab and scripts/test: choose the Python environment and bring the
# project's installation in it up to date.
#   use_env EXTRA      EXTRA is "" (the lab) or "test"; sets PY to the environment's python
# The active virtual environment is used if there is one; otherwise .venv/ in the checkout
# is created once and reused. The install is redone only when pyproject.toml, the extra or
# the Python changed (a stamp file records what was installed), and under a lock, so two
# commands started at once neither install twice nor see a half-made environment.

_stamp_of() {  # what an install of extra $1 into python $2 from this checkout depends on
  { cat pyproject.toml; echo "extra=$1 checkout=$(pwd)"; "$2" -c 'import sys; print(sys.version)'; } \
    | "$2" -c 'import hashlib, sys; print(hashlib.sha256(sys.stdin.buffer.read()).hexdigest())'
}

use_env() {
  local extra="$1" venv base lockfile stamp_dir want spec
  if [ -n "${VIRTUAL_ENV:-}" ]; then
    venv="$VIRTUAL_ENV"
  else
    venv="$(pwd)/.venv"
  fi
  lockfile="$(pwd)/.venv.lock"
  if command -v flock >/dev/null 2>&1; then
    exec 9>"$lockfile"
    flock 9
  fi
  if [ ! -x "$venv/bin/python" ]; then
    base="${PYTHON:-python3}"
    if ! "$base" -c 'import sys; sys.exit(not ((3, 10) <= sys.version_info[:2] <= (3, 13)))' 2>/dev/null; then
      echo "error: Attitude Lab needs Python 3.10 to 3.13; $base is $("$base" --version 2>&1). Set PYTHON=python3.12 (say) or activate a virtual environment." >&2
      return 1
    fi
    echo "creating a virtual environment in $venv" >&2
    rm -rf "$venv"
    "$base" -m venv "$venv" || { echo "error: could not create $venv (on Debian/Ubuntu: apt-get install python3-venv)" >&2; return 1; }
  fi
  PY="$venv/bin/python"
  stamp_dir="$venv/.attitude-lab"
  mkdir -p "$stamp_dir"
  want="$(_stamp_of "$extra" "$PY")"
  # an install with the test extra also serves the lab
  if [ "$(cat "$stamp_dir/$extra.stamp" 2>/dev/null)" != "$want" ] && \
     { [ -n "$extra" ] || [ "$(cat "$stamp_dir/test.stamp" 2>/dev/null)" != "$(_stamp_of test "$PY")" ]; }; then
    spec="."; [ -n "$extra" ] && spec=".[$extra]"
    echo "installing Attitude Lab ($spec) into $venv" >&2
    "$PY" -m pip install -q --disable-pip-version-check -e "$spec" || return 1
    echo "$want" >"$stamp_dir/$extra.stamp"
  fi
  if command -v flock >/dev/null 2>&1; then
    flock -u 9
    exec 9>&-
  fi
  export PATH="$venv/bin:$PATH"
}
