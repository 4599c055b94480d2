#!/usr/bin/env bash
# Install the requirements and start the workbench at http://localhost:8501
# (scripts/serve.py is `streamlit run app.py` with the heavy imports done before the first visitor)
# Extra arguments go to streamlit, e.g.: bash scripts/run.sh --server.port 8600
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install -q --disable-pip-version-check -r requirements.txt
exec .venv/bin/python scripts/serve.py "$@"
