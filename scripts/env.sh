# Shared set-up of the project scripts: toolchain on PATH, project-local Python venv with the
# pinned packages of scripts/requirements.txt (fmpy). Source it; it installs what is missing.
export PATH="$HOME/.cargo/bin:$PATH"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
ensure_venv() {
    local stamp="$VENV/.requirements.sha1"
    local want
    want="$(sha1sum "$ROOT/scripts/requirements.txt" | cut -d' ' -f1)"
    if [ ! -x "$VENV/bin/python" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
        echo "== setting up $VENV (pip install -r scripts/requirements.txt)"
        python3 -m venv "$VENV"
        "$VENV/bin/pip" install --quiet --disable-pip-version-check -r "$ROOT/scripts/requirements.txt"
        echo "$want" > "$stamp"
    fi
}
