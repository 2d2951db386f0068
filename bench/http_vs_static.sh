#!/usr/bin/env bash
# SPAT's cached reads beside nginx serving the same bytes as static files, on the same
# machine, back to back (issue "read path within 2x of a static file server"):
#   GET  /api/v1/tasks/{napkin}/template      GET /api/v1/tasks/{napkin}/plan
#   POST /api/v1/tasks/{napkin}/place         GET /api/v1/environments/{demo}/search?item=…
# SPAT: `spat serve --demo` (release build, SQLite in a temp dir). nginx (Debian package
# `nginx`, own config and prefix in a temp dir, own port, access log on) serves each of
# SPAT's actual answer bodies, saved as a file (POSTs answered with the file too).
# Per endpoint: wrk -t2 -c16 unpaced (UNPACED_S s), then paced at RATE/s on CONNS
# connections (PACED_S s, bench/paced.lua), nginx and SPAT back to back; prints req/s,
# p50/p90/p99 of each, the ratios, and SPAT's RSS (/proc) before and after.
# MIXED_MINUTES=N: instead, N minutes of mixed load (template, plan, place, search reads
# plus snapshot posts and crowd placements), SPAT's RSS printed every minute.
# Usage: bash bench/http_vs_static.sh   (BIN, UNPACED_S, PACED_S, RATE, CONNS override)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-target/release/spat}
UNPACED_S=${UNPACED_S:-10}; PACED_S=${PACED_S:-30}; RATE=${RATE:-1000}; CONNS=${CONNS:-4}
MIXED_MINUTES=${MIXED_MINUTES:-0}
SPAT_PORT=${SPAT_PORT:-18281}; NGINX_PORT=${NGINX_PORT:-18282}
[ -x "$BIN" ] || cargo build --release --bin spat
for tool in wrk nginx jq curl; do
  command -v "$tool" >/dev/null || [ -x "/usr/sbin/$tool" ] ||
    { echo "install $tool: apt-get install -y $tool" >&2; exit 1; }
done
NGINX=$(command -v nginx || echo /usr/sbin/nginx)
export SPAT_ADMIN_TOKEN=bench-admin-token-0123456789
ADMIN="Authorization: Bearer $SPAT_ADMIN_TOKEN"
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT

echo "date: $(date -u +%FT%TZ)  commit: $(git rev-parse --short HEAD 2>/dev/null || echo '?')  $(nproc) cores"
echo "uptime before: $(uptime)"

# SPAT. The per-token rate limit (100/s by default) would refuse a benchmark's admin-token
# searches; it is raised for this run only.
"$BIN" serve --database-url "sqlite://$tmp/spat.db" --demo --bind 127.0.0.1:$SPAT_PORT \
  --workers 1 --debounce-ms 200 --token-rate 100000000 >"$tmp/spat.log" 2>&1 &
spat_pid=$!; pids+=("$spat_pid")
BASE=http://127.0.0.1:$SPAT_PORT
for _ in $(seq 1 300); do curl -sf "$BASE/readyz" >/dev/null && break; sleep 0.1; done
task=$(curl -s "$BASE/api/v1/tasks" | jq '.items[] | select(.name=="napkin") | .id')
for _ in $(seq 1 300); do curl -sf "$BASE/api/v1/tasks/$task/template" >/dev/null && break; sleep 0.1; done
env_id=$(curl -s "$BASE/api/v1/environments" -H "$ADMIN" | jq '.items[0].id')
item=$(curl -s "$BASE/api/v1/environments/$env_id" -H "$ADMIN" | jq -r '.items[0]')
PLACE='{"item": "Fork", "present": [{"kind": "item", "name": "Napkin"}], "samples": 5}'

# nginx over the same bytes.
mkdir -p "$tmp/www" "$tmp/nginx/logs"
curl -sf "$BASE/api/v1/tasks/$task/template" -o "$tmp/www/template.json"
curl -sf "$BASE/api/v1/tasks/$task/plan" -o "$tmp/www/plan.json"
curl -sf -X POST "$BASE/api/v1/tasks/$task/place" -H 'Content-Type: application/json' -d "$PLACE" -o "$tmp/www/place.json"
curl -sf "$BASE/api/v1/environments/$env_id/search?item=$item" -H "$ADMIN" -o "$tmp/www/search.json"
user_line=""; [ "$(id -u)" = 0 ] && user_line="user root;"
cat >"$tmp/nginx/nginx.conf" <<CONF
$user_line
worker_processes auto;
daemon off;
pid $tmp/nginx/nginx.pid;
error_log $tmp/nginx/logs/error.log;
events { worker_connections 1024; }
http {
  access_log $tmp/nginx/logs/access.log;
  client_body_temp_path $tmp/nginx/body; proxy_temp_path $tmp/nginx/proxy;
  fastcgi_temp_path $tmp/nginx/fastcgi; uwsgi_temp_path $tmp/nginx/uwsgi; scgi_temp_path $tmp/nginx/scgi;
  default_type application/json;
  sendfile on; tcp_nopush on; tcp_nodelay on;
  keepalive_requests 100000000; keepalive_timeout 75s;
  server {
    listen 127.0.0.1:$NGINX_PORT;
    root $tmp/www;
    # A POST to a static file is a 405 by default: answer it with the file, like SPAT.
    error_page 405 =200 \$uri;
  }
}
CONF
"$NGINX" -p "$tmp/nginx" -c "$tmp/nginx/nginx.conf" -e "$tmp/nginx/logs/error.log" &
pids+=("$!")
NG=http://127.0.0.1:$NGINX_PORT
for _ in $(seq 1 100); do curl -sf "$NG/plan.json" >/dev/null && break; sleep 0.1; done

rss() { awk '/VmRSS/ {print $2 / 1024}' "/proc/$spat_pid/status"; }

# wrk RATE METHOD BODY URL [header]: prints "rps p50 p90 p99 errors".
run_wrk() {
  local rate=$1 method=$2 body=$3 url=$4 hdr=${5:-} conns threads secs out
  if [ "$rate" = 0 ]; then conns=16; threads=2; secs=$UNPACED_S; else conns=$CONNS; threads=2; secs=$PACED_S; fi
  local args=(-t"$threads" -c"$conns" -d"${secs}s" -s bench/paced.lua)
  [ -n "$hdr" ] && args+=(-H "$hdr")
  if [ -n "$body" ]; then
    out=$(RATE=$rate CONNS=$conns METHOD=$method BODY=$body wrk "${args[@]}" "$url")
  else
    out=$(RATE=$rate CONNS=$conns METHOD=$method wrk "${args[@]}" "$url")
  fi
  echo "$out" | awk '
    /^requests/ { rps = $6; gsub(/[(\/s);]/, "", rps); err = $9 + $11 + $13 + $15 + $17 }
    /^latency/ { p50 = $3; p90 = $6; p99 = $9 }
    END { printf "%s %s %s %s %s\n", rps, p50, p90, p99, err }'
}

if [ "$MIXED_MINUTES" != 0 ]; then
  robot=$(curl -s -X POST "$BASE/api/v1/tokens" -H "$ADMIN" -H 'Content-Type: application/json' \
    -d "{\"name\": \"bench\", \"scope\": \"robot\", \"environment_id\": $env_id}" | jq -r .token)
  surface=$(curl -s "$BASE/api/v1/environments/$env_id" -H "$ADMIN" | jq -r '.surfaces[0]')
  secs=$((MIXED_MINUTES * 60))
  echo "mixed load for $MIXED_MINUTES min: template 300/s, plan 100/s, place 200/s, search 200/s, snapshots 50/s, crowd placements 10/s"
  echo "minute 0: RSS $(rss) MiB"
  load=()
  RATE=300 CONNS=2 wrk -t1 -c2 -d"${secs}s" -s bench/paced.lua "$BASE/api/v1/tasks/$task/template" >"$tmp/m1" &
  load+=("$!")
  RATE=100 CONNS=1 wrk -t1 -c1 -d"${secs}s" -s bench/paced.lua "$BASE/api/v1/tasks/$task/plan" >"$tmp/m2" &
  load+=("$!")
  RATE=200 CONNS=2 METHOD=POST BODY=$PLACE wrk -t1 -c2 -d"${secs}s" -s bench/paced.lua "$BASE/api/v1/tasks/$task/place" >"$tmp/m3" &
  load+=("$!")
  RATE=200 CONNS=2 wrk -t1 -c2 -d"${secs}s" -s bench/paced.lua -H "$ADMIN" "$BASE/api/v1/environments/$env_id/search?item=$item" >"$tmp/m4" &
  load+=("$!")
  # Snapshots: the observed time moves on with the clock (now), so each one is in order.
  cat >"$tmp/snap.lua" <<LUA
request = function()
  local body = string.format('{"surface": "$surface", "observed_at": %d, "items": ["$item"]}', os.time() * 1000)
  return wrk.format("POST", nil, {["Content-Type"] = "application/json", ["Authorization"] = "Bearer $robot"}, body)
end
delay = function() return 20 end
LUA
  wrk -t1 -c1 -d"${secs}s" -s "$tmp/snap.lua" "$BASE/api/v1/environments/$env_id/snapshots" >"$tmp/m5" &
  load+=("$!")
  (
    end=$(( $(date +%s) + secs ))
    while [ "$(date +%s)" -lt "$end" ]; do
      s=$(curl -s -X POST "$BASE/api/v1/tasks/$task/sessions")
      sid=$(echo "$s" | jq .session.id 2>/dev/null || echo null); tok=$(echo "$s" | jq -r .token 2>/dev/null || echo)
      for i in 0 1 2 3 4; do
        curl -s -o /dev/null -X POST "$BASE/api/v1/sessions/$sid/placements" -H "Authorization: Bearer $tok" \
          -H 'Content-Type: application/json' \
          -d "{\"item\": \"Fork\", \"surface\": \"Dining Table\", \"pose\": {\"x\": -0.27, \"y\": -0.2, \"theta\": 0}, \"seq\": $i}"
        sleep 0.1
      done
      curl -s -o /dev/null -X POST "$BASE/api/v1/sessions/$sid/complete" -H "Authorization: Bearer $tok"
    done
  ) &
  load+=("$!")
  for m in $(seq 1 "$MIXED_MINUTES"); do
    sleep 60
    echo "minute $m: RSS $(rss) MiB  ($(uptime | sed 's/.*load/load/'))"
  done
  for p in "${load[@]}"; do wait "$p" 2>/dev/null || true; done
  echo "after the load: RSS $(rss) MiB"
  for f in m1 m2 m3 m4; do echo "$f: $(grep -E '^requests' "$tmp/$f")"; done
  echo "snapshots: $(grep -E 'Requests/sec|Non-2xx' "$tmp/m5" | tr '\n' ' ')"
  echo "template version at the end: $(curl -s "$BASE/api/v1/tasks/$task/template" | jq .version)"
  echo "uptime after: $(uptime)"
  exit 0
fi

printf '%-9s %7s | %9s %9s %6s | %-23s | %-23s | %6s | %s\n' endpoint bytes "SPAT r/s" "nginx r/s" ratio \
  "SPAT p50/p90/p99 ms" "nginx p50/p90/p99 ms" "p99 x" "SPAT RSS MiB before/after"
bench_one() {
  local name=$1 method=$2 body=$3 path=$4 hdr=${5:-}
  local bytes before after su nu sp np
  bytes=$(stat -c %s "$tmp/www/$name.json")
  before=$(rss)
  nu=$(run_wrk 0 "$method" "$body" "$NG/$name.json" "$hdr")
  su=$(run_wrk 0 "$method" "$body" "$BASE$path" "$hdr")
  np=$(run_wrk "$RATE" "$method" "$body" "$NG/$name.json" "$hdr")
  sp=$(run_wrk "$RATE" "$method" "$body" "$BASE$path" "$hdr")
  after=$(rss)
  read -r s_rps _ _ _ s_err <<<"$su"; read -r n_rps _ _ _ n_err <<<"$nu"
  read -r _ s50 s90 s99 sp_err <<<"$sp"; read -r _ n50 n90 n99 np_err <<<"$np"
  printf '%-9s %7s | %9.0f %9.0f %6.3f | %7s %7s %7s | %7s %7s %7s | %6.2f | %.1f / %.1f\n' \
    "$name" "$bytes" "$s_rps" "$n_rps" "$(echo "$s_rps / $n_rps" | bc -l)" \
    "$s50" "$s90" "$s99" "$n50" "$n90" "$n99" "$(echo "$s99 / $n99" | bc -l)" "$before" "$after"
  if [ "$s_err$n_err$sp_err$np_err" != 0000 ]; then
    echo "  errors (non-2xx, socket): SPAT unpaced $s_err paced $sp_err; nginx unpaced $n_err paced $np_err"
  fi
}
bench_one template GET "" "/api/v1/tasks/$task/template"
bench_one plan GET "" "/api/v1/tasks/$task/plan"
bench_one place POST "$PLACE" "/api/v1/tasks/$task/place"
bench_one search GET "" "/api/v1/environments/$env_id/search?item=$item" "$ADMIN"
echo "unpaced: wrk -t2 -c16 ${UNPACED_S}s; paced: $RATE/s on $CONNS connections ${PACED_S}s (bench/paced.lua)"
echo "goals: r/s ratio >= 0.40, p99 ratio <= 2"
echo "uptime after: $(uptime)"
