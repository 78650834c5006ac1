#!/usr/bin/env python3
"""Drives a running `mcbench serve` and prints its RSS (VmRSS, /proc/PID/status) as it goes:
the measurement behind README "Performance", service memory over a long run.

  scripts/serve-memory.py PORT PID small ROUNDS   rounds of a small rail-sim job: submit, poll
                                                  to the end, result, list, health, metrics,
                                                  a 404 and a bad spec
  scripts/serve-memory.py PORT PID cycles CYCLES  cycles of 600 bad specs (each a plan: the
                                                  planner replaces its cache every 500) and one
                                                  job of every bundled scenario
Standard library only; run the server with --port 0 and pass the port it prints."""
import json
import sys
import time
import urllib.error
import urllib.request

SCENARIOS = ["lab-global", "lab-kidnapped", "lab-recorded", "lab-sim", "mrclam-recorded",
             "mrclam-sim", "rail-sim", "rail-test", "rail-training1"]


def main():
    port, pid, mode, count = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
    base = f"http://127.0.0.1:{port}"
    requests = 0

    def rss_mb():
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024
        return float("nan")

    def req(method, path, body=None):
        nonlocal requests
        requests += 1
        r = urllib.request.Request(base + path, data=body, method=method,
                                   headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(r, timeout=120) as f:
                return f.status, f.read()
        except urllib.error.HTTPError as e:
            return e.code, e.read()

    def run_job(spec):
        _, body = req("POST", "/v1/jobs", json.dumps(spec).encode())
        job = json.loads(body)["id"]
        while json.loads(req("GET", f"/v1/jobs/{job}")[1])["status"] not in (
                "succeeded", "failed", "cancelled"):
            time.sleep(0.05)
        req("GET", f"/v1/jobs/{job}/result")
        return job

    print(f"0 requests: rss {rss_mb():.1f} MB", flush=True)
    t0 = time.time()
    for i in range(1, count + 1):
        if mode == "small":
            run_job({"version": 1, "scenario": "rail-sim", "trials": 4, "seed": i})
            for path in ("/v1/jobs", "/v1/health", "/metrics", "/v1/jobs/nope"):
                req("GET", path)
            req("POST", "/v1/jobs", b'{"version": 1, "scenario": "rail-sim", "trials": "x"}')
        else:
            for k in range(600):
                bad = {"version": 1, "scenario": SCENARIOS[k % len(SCENARIOS)], "trials": "x"}
                req("POST", "/v1/jobs", json.dumps(bad).encode())
            for k, scenario in enumerate(SCENARIOS):
                run_job({"version": 1, "scenario": scenario, "trials": 1, "seed": 10 * i + k})
        if mode != "small" or i % 25 == 0 or i == count:
            print(f"{mode} {i}: {requests} requests, rss {rss_mb():.1f} MB, {time.time() - t0:.0f} s",
                  flush=True)


if __name__ == "__main__":
    main()
