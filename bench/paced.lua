-- wrk script: pace every connection so the whole run offers a fixed request rate.
-- RATE (requests/s in total) and CONNS come from the environment; BODY/METHOD optional.
local rate = tonumber(os.getenv("RATE") or "1000")
local conns = tonumber(os.getenv("CONNS") or "10")
local body = os.getenv("BODY")
local method = os.getenv("METHOD") or "GET"
local gap_ms = 1000 * conns / rate

request = function()
  if body then
    return wrk.format(method, nil, {["Content-Type"] = "application/json"}, body)
  end
  return wrk.format(method)
end

delay = function()
  return gap_ms
end

done = function(summary, latency, requests)
  io.write(string.format("requests %d in %.1f s (%.0f/s); errors: connect %d read %d write %d status %d timeout %d\n",
    summary.requests, summary.duration / 1e6, summary.requests / (summary.duration / 1e6),
    summary.errors.connect, summary.errors.read, summary.errors.write, summary.errors.status, summary.errors.timeout))
  io.write(string.format("latency p50 %.2f ms, p90 %.2f ms, p99 %.2f ms, max %.2f ms\n",
    latency:percentile(50) / 1000, latency:percentile(90) / 1000, latency:percentile(99) / 1000, latency.max / 1000))
end
