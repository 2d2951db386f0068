-- wrk script: pace every connection so the whole run offers a fixed request rate.
-- RATE (requests/s in total; 0 = unpaced, as fast as the server answers) and CONNS come
-- from the environment; BODY/METHOD optional. Headers given with -H are kept.
local rate = tonumber(os.getenv("RATE") or "1000")
local conns = tonumber(os.getenv("CONNS") or "10")
local body = os.getenv("BODY")
local method = os.getenv("METHOD") or "GET"
local gap_ms = rate > 0 and 1000 * conns / rate or 0

request = function()
  local headers = {}
  for k, v in pairs(wrk.headers) do headers[k] = v end
  if body then
    headers["Content-Type"] = "application/json"
    return wrk.format(method, nil, headers, body)
  end
  return wrk.format(method, nil, headers)
end

if gap_ms > 0 then
  delay = function()
    return gap_ms
  end
end

done = function(summary, latency, requests)
  io.write(string.format("requests %d in %.1f s (%.0f/s); errors: connect %d read %d write %d status %d timeout %d\n",
    summary.requests, summary.duration / 1e6, summary.requests / (summary.duration / 1e6),
    summary.errors.connect, summary.errors.read, summary.errors.write, summary.errors.status, summary.errors.timeout))
  io.write(string.format("latency p50 %.3f ms, p90 %.3f ms, p99 %.3f ms, max %.3f ms\n",
    latency:percentile(50) / 1000, latency:percentile(90) / 1000, latency:percentile(99) / 1000, latency.max / 1000))
end
