# Sourced by the scripts: sets `py` to a python3 that can import Jinja2 (the first on PATH, then
# Debian's), or stops with a message naming the calling script ($1) and what to run.
py=""
for cand in "$(command -v python3 || true)" /usr/bin/python3; do
  if [ -n "$cand" ] && "$cand" -c 'import jinja2' 2>/dev/null; then py="$cand"; break; fi
done
if [ -z "$py" ]; then echo "$1: no python3 with Jinja2; run scripts/setup.sh" >&2; exit 1; fi
