"""Scheduler-stall probe: a busy loop that records every gap over 5 ms between two clock
reads. On an idle machine any gap is time the process was not running (VM preemption,
host contention). Run it beside an HTTP benchmark to tell service tails from platform tails.
Usage: python3 bench/jitter.py [seconds]"""
import sys
import time

seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 10.0
t0 = last = time.perf_counter()
gaps = []
while time.perf_counter() - t0 < seconds:
    now = time.perf_counter()
    if now - last > 0.005:
        gaps.append(now - last)
    last = now
gaps.sort()
print(f"{len(gaps)} stalls over 5 ms in {seconds:.0f} s; longest (ms): "
      + ", ".join(f"{g * 1000:.1f}" for g in gaps[-8:]))
