#!/usr/bin/env bash
# Regenerates the Python client in clients/python/spat-client from the committed OpenAPI
# document (openapi/openapi.json) with openapi-python-client (tests/python/requirements.txt).
# Usage: clients/python/generate.sh [output dir]   (PYTHON selects the interpreter)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-$here/spat-client}"
"${PYTHON:-python3}" -m openapi_python_client generate \
  --path "$root/openapi/openapi.json" \
  --config "$here/config.yaml" \
  --output-path "$out" \
  --overwrite
