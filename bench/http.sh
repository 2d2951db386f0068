#!/usr/bin/env bash
# Load-tests the read path over loopback with wrk (Debian package `wrk`):
#   GET /api/v1/tasks/{napkin}/template and POST /api/v1/tasks/{napkin}/place
# at a paced 1 000 requests/s for DURATION seconds, on SQLite and on PostgreSQL, and times a
# retrain end to end (last placement posted → new version served).
# Usage: bash bench/http.sh   (RATE, DURATION, CONNS override; needs a release build)
set -euo pipefail
cd "$(dirname "$0")/.."
RATE=${RATE:-1000}; DURATION=${DURATION:-30}; CONNS=${CONNS:-10}
BIN=${BIN:-target/release/spat}
[ -x "$BIN" ] || cargo build --release --bin spat
command -v wrk >/dev/null || { echo "install wrk: apt-get install -y wrk" >&2; exit 1; }
export SPAT_ADMIN_TOKEN=bench-admin-token-0123456789
PORT=18080
BASE=http://127.0.0.1:$PORT

run_backend() {
  local name=$1 url=$2
  echo "== $name"
  "$BIN" serve --database-url "$url" --demo --bind 127.0.0.1:$PORT --workers 1 --debounce-ms 200 >/tmp/spat-bench.log 2>&1 &
  local pid=$!
  trap "kill $pid 2>/dev/null || true" RETURN
  for _ in $(seq 1 100); do curl -sf "$BASE/readyz" >/dev/null && break; sleep 0.1; done
  local task
  task=$(curl -s "$BASE/api/v1/tasks" | jq '.items[] | select(.name=="napkin") | .id')
  for _ in $(seq 1 200); do curl -sf "$BASE/api/v1/tasks/$task/template" >/dev/null && break; sleep 0.1; done
  echo "-- GET template ($RATE/s, ${DURATION}s, $CONNS connections)"
  RATE=$RATE CONNS=$CONNS wrk -t2 -c"$CONNS" -d"${DURATION}s" -s bench/paced.lua "$BASE/api/v1/tasks/$task/template" | grep -E "^(requests|latency)"
  echo "-- POST place ($RATE/s, ${DURATION}s, $CONNS connections)"
  RATE=$RATE CONNS=$CONNS METHOD=POST BODY='{"item": "Fork", "present": [{"kind": "item", "name": "Napkin"}], "samples": 5}' \
    wrk -t2 -c"$CONNS" -d"${DURATION}s" -s bench/paced.lua "$BASE/api/v1/tasks/$task/place" | grep -E "^(requests|latency)"
  echo "-- retrain end to end: import 20 sessions, wait for the next version"
  local before cfg body start end
  before=$(curl -s "$BASE/api/v1/tasks/$task/template" | jq .version)
  cfg=$(curl -s "$BASE/api/v1/worlds/1" | jq '.configurations[0].id')
  body=$(jq -n --argjson c "$cfg" '[range(20) | {external_id: ("bench-\(.)-\(now)"), configuration_id: $c, placements: [
      {item: "Plate", surface: "Dining Table", pose: {x: 0.0, y: -0.2, theta: 0}, seq: 0},
      {item: "Napkin", surface: "Dining Table", pose: {x: -0.24, y: -0.2, theta: 0}, seq: 1},
      {item: "Fork", surface: "Dining Table", pose: {x: -0.27, y: -0.2, theta: 0}, seq: 2},
      {item: "Spoon", surface: "Dining Table", pose: {x: -0.21, y: -0.2, theta: 0}, seq: 3},
      {item: "Cup", surface: "Dining Table", pose: {x: 0.16, y: -0.01, theta: 0}, seq: 4}]}]')
  start=$(date +%s%N)
  curl -s -X POST "$BASE/api/v1/tasks/$task/import" -H "Authorization: Bearer $SPAT_ADMIN_TOKEN" \
    -H 'Content-Type: application/json' -d "$body" >/dev/null
  until [ "$(curl -s "$BASE/api/v1/tasks/$task/template" | jq .version)" -gt "$before" ]; do sleep 0.01; done
  end=$(date +%s%N)
  echo "new version served $(( (end - start) / 1000000 )) ms after the import (debounce 200 ms included)"
}

tmp=$(mktemp -d)
run_backend sqlite "sqlite://$tmp/bench.db"
db="spat_bench_$$"
psql -q -h 127.0.0.1 -U postgres -c "CREATE DATABASE $db" postgres
run_backend postgres "postgres://postgres@127.0.0.1:5432/$db"
psql -q -h 127.0.0.1 -U postgres -c "DROP DATABASE $db WITH (FORCE)" postgres
rm -rf "$tmp"
