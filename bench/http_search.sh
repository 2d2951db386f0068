#!/usr/bin/env bash
# Object search over HTTP (issue 4): snapshot ingest rate and suggestion latency.
#
# Starts `spat serve` on a fresh database (a temp SQLite file, or a fresh PostgreSQL
# database with BACKEND=postgres), creates an environment with SURFACES surfaces and ITEMS
# items, then with wrk:
#   1. posts snapshots for DURATION (one connection: SQLite serialises writes anyway, and
#      in-order times keep every snapshot applied), printing the rate;
#   2. with the models built, asks `GET …/search` for DURATION on CONNS connections,
#      printing the latency percentiles (target: p99 under 2 ms).
#
# Usage: bench/http_search.sh            (needs target/release/spat or SPAT_BIN, wrk, jq)
#        BACKEND=postgres PG_ADMIN=postgres://postgres@127.0.0.1:5432/postgres bench/http_search.sh
set -euo pipefail

cd "$(dirname "$0")/.."
BIN=${SPAT_BIN:-${CARGO_TARGET_DIR:-target}/release/spat}
BACKEND=${BACKEND:-sqlite}
PORT=${PORT:-18089}
SURFACES=${SURFACES:-100}
ITEMS=${ITEMS:-20}
DURATION=${DURATION:-10s}
CONNS=${CONNS:-8}
THREADS=${THREADS:-2}
ADMIN=bench-admin-token-0123456789
BASE=http://127.0.0.1:$PORT

for tool in wrk jq curl; do
    command -v $tool >/dev/null || { echo "needs $tool (apt-get install -y $tool)"; exit 1; }
done
[ -x "$BIN" ] || { echo "no binary at $BIN: cargo build --release, or set SPAT_BIN"; exit 1; }

TMP=$(mktemp -d)
PGDB=""
if [ "$BACKEND" = postgres ]; then
    PG_ADMIN=${PG_ADMIN:-postgres://postgres@127.0.0.1:5432/postgres}
    PGDB=spat_bench_$$
    psql "$PG_ADMIN" -qc "CREATE DATABASE $PGDB" >/dev/null
    DB_URL="${PG_ADMIN%/*}/$PGDB"
else
    DB_URL="sqlite://$TMP/spat.db"
fi

cleanup() {
    [ -n "${SERVER:-}" ] && kill "$SERVER" 2>/dev/null && wait "$SERVER" 2>/dev/null || true
    [ -n "$PGDB" ] && psql "$PG_ADMIN" -qc "DROP DATABASE IF EXISTS $PGDB WITH (FORCE)" >/dev/null || true
    rm -rf "$TMP"
}
trap cleanup EXIT

# No per-token rate limit: every request here carries the one robot token.
RUST_LOG=warn SPAT_ADMIN_TOKEN=$ADMIN "$BIN" serve --database-url "$DB_URL" --bind 127.0.0.1:$PORT \
    --token-rate 1000000000 >"$TMP/server.log" 2>&1 &
SERVER=$!
for _ in $(seq 100); do curl -sf $BASE/readyz >/dev/null && break; sleep 0.1; done
curl -sf $BASE/readyz >/dev/null || { cat "$TMP/server.log"; exit 1; }

surfaces=$(jq -nc --argjson n "$SURFACES" '[range($n) | "surface \(.)"]')
items=$(jq -nc --argjson n "$ITEMS" '[range($n) | "item \(.)"]')
created=$(curl -sf -X POST $BASE/api/v1/environments -H "authorization: Bearer $ADMIN" \
    -H 'content-type: application/json' \
    -d "{\"name\": \"bench\", \"surfaces\": $surfaces, \"items\": $items}")
ENV=$(jq -r .environment.id <<<"$created")
TOKEN=$(jq -r .robot_token <<<"$created")

# Snapshots: surface k % SURFACES at 1 s steps; each sees a pseudo-random few items, so
# pairs appear, are marked gone and Alg. 5 folds removals.
cat >"$TMP/ingest.lua" <<EOF
-- Thread t of T posts surfaces k with k % T == t, so threads never race on a surface;
-- args[1] offsets the times so a later run is newer than an earlier one; args[2] = T.
local s, items = $SURFACES, $ITEMS
local threads = {}
function setup(thread)
    thread:set("tid", #threads)
    table.insert(threads, thread)
end
function init(args)
    tid = tid or 0
    nthreads = tonumber(args[2] or "1")
    n = tonumber(args[1] or "0")
end
wrk.method = "POST"
wrk.headers["content-type"] = "application/json"
wrk.headers["authorization"] = "Bearer $TOKEN"
request = function()
    n = n + 1
    local k = n * nthreads + tid
    local seen = {}
    for i = 0, items - 1 do
        if (k * 7 + i * 13) % 17 < 2 then seen[#seen + 1] = '"item ' .. i .. '"' end
    end
    local body = string.format('{"surface": "surface %d", "observed_at": %d, "items": [%s]}',
        k % s, 1704092400000 + k * 1000, table.concat(seen, ","))
    return wrk.format(nil, "/api/v1/environments/$ENV/snapshots", nil, body)
end
EOF

echo "== $BACKEND: $SURFACES surfaces, $ITEMS items; $DURATION each; $(nproc) cores"
echo "-- ingest (POST /snapshots, 1 connection)"
wrk -t1 -c1 -d"$DURATION" --latency -s "$TMP/ingest.lua" $BASE | grep -E "Requests/sec|50%|99%|Non-2xx|requests in"
AUTH="authorization: Bearer $TOKEN"
stored=$(curl -sf -H "$AUTH" $BASE/api/v1/environments/$ENV | jq .snapshots)
models=$(curl -sf -H "$AUTH" "$BASE/api/v1/environments/$ENV/models" | jq -c '[(.pairs | length), (.pairs | map(.removals) | add)]')
echo "   stored snapshots: $stored; [pairs, removals folded]: $models"

echo "-- ingest (POST /snapshots, $CONNS connections)"
wrk -t"$THREADS" -c"$CONNS" -d"$DURATION" --latency -s "$TMP/ingest.lua" $BASE -- 100000000 "$THREADS" | grep -E "Requests/sec|50%|99%|Non-2xx|requests in"

stale=$(curl -sf -H "$AUTH" "$BASE/api/v1/environments/$ENV/models" | jq '[.clocks[].stale] | add')
echo "   snapshots flagged out of order (concurrent commits): $stale"

echo "-- search (GET /search?item=item 3&strategy=tpm, $CONNS connections)"
wrk -t"$THREADS" -c"$CONNS" -d"$DURATION" --latency -H "$AUTH" \
    "$BASE/api/v1/environments/$ENV/search?item=item%203&at=1704196800000" | grep -E "Requests/sec|50%|75%|90%|99%|Non-2xx|requests in"
echo "-- search, 1 connection"
wrk -t1 -c1 -d"$DURATION" --latency -H "$AUTH" \
    "$BASE/api/v1/environments/$ENV/search?item=item%203&at=1704196800000" | grep -E "Requests/sec|50%|75%|90%|99%|Non-2xx"
