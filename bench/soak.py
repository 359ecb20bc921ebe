#!/usr/bin/env python3
"""Soak benchmark (not a test; docs/performance.md, "Soak"): a long coupled run with periodic
checkpoints, a SIGTERM in the middle and a --restart, against the same run uninterrupted.

Checks: no pebble lost (pebbles.csv and summary.json hold every pebble, none outside the cavity),
no drift in the pebble count (every coupling_log.csv row after the fill has the full count), and
the restarted run's final state equal bit for bit to the uninterrupted one's (pebbles.csv and
checkpoint.dem/.coupling byte-identical).

  bench/soak.py                                   # 30,000 pebbles, 1,000,000 steps (hours)
  bench/soak.py --pebbles 2000 --steps 20000      # a quick try (minutes)
  make soak SOAK_ARGS="--pebbles 2000 --steps 20000"
"""
import argparse
import csv
import filecmp
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def set_key(text, table, key, value):
    """Sets `key = value` in [table] of a TOML text (replaces the line, or adds it)."""
    lines = text.splitlines()
    start = next(i for i, l in enumerate(lines) if l.strip() == f"[{table}]")
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("[")), len(lines))
    for i in range(start + 1, end):
        if re.match(rf"\s*{re.escape(key)}\s*=", lines[i]):
            lines[i] = f"{key} = {value}"
            break
    else:
        lines.insert(end, f"{key} = {value}")
    return "\n".join(lines) + "\n"


def make_case(args, path):
    text = (ROOT / "cases" / "fhr-case1.toml").read_text()
    dt = 5.0e-5
    text = set_key(text, "case", "name", '"soak"')
    text = set_key(text, "pebbles", "count", str(args.pebbles))
    text = set_key(text, "dem", "time_step", repr(dt))
    text = set_key(text, "dem.settle", "max_time", repr(args.steps * dt + 1.0))
    text = set_key(text, "coupling", "exchange_interval", str(args.exchange_interval))
    text = set_key(text, "coupling", "checkpoint_interval", str(args.checkpoint_interval))
    text = set_key(text, "coupling", "stop_at_step", str(args.steps))  # a fixed length
    # Never "converged": the run ends at stop_at_step.
    text = set_key(text, "coupling", "converged_exchanges", "1000")
    text = set_key(text, "dem.settle", "kinetic_energy_per_pebble", "1.0e-30")
    text = set_key(text, "output", "vtk_interval", "0.0")
    text = set_key(text, "output", "figures", "false")
    path.write_text(text)


def run(cmd, log, **kw):
    with open(log, "w") as f:
        return subprocess.Popen(cmd, stdout=f, stderr=subprocess.STDOUT, **kw)


def checkpoint_step(out):
    try:
        return json.loads((out / "checkpoint.json").read_text())["dem_steps"]
    except (OSError, ValueError, KeyError):
        return -1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--pebbles", type=int, default=30000)
    ap.add_argument("--steps", type=int, default=1000000)
    ap.add_argument("--exchange-interval", type=int, default=1000, help="DEM steps per exchange")
    ap.add_argument("--checkpoint-interval", type=int, default=50, help="exchanges per checkpoint")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--binary", default=str(ROOT / "build" / "pebsim"))
    ap.add_argument("--work", default=str(ROOT / "results" / "soak"))
    args = ap.parse_args()
    work = Path(args.work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    case = work / "soak.toml"
    make_case(args, case)
    base = [args.binary, "run", str(case), "-q", "-t", str(args.threads)]
    print(f"soak: {args.pebbles} pebbles, {args.steps} DEM steps, exchange every "
          f"{args.exchange_interval}, checkpoint every {args.checkpoint_interval} exchanges, "
          f"{args.threads} threads; in {work}", flush=True)

    # 1. The uninterrupted run (stop_at_step ends it: status "interrupted", exit 130).
    a = work / "uninterrupted"
    t0 = time.time()
    rc = run(base + ["--output", str(a)], work / "uninterrupted.log").wait()
    wall_a = time.time() - t0
    print(f"uninterrupted: exit {rc}, {wall_a:.1f} s", flush=True)
    if rc != 130:
        sys.exit(f"soak: the uninterrupted run failed (exit {rc}); see {work}/uninterrupted.log")

    # 2. The same run, SIGTERM once a checkpoint at or past half the steps exists.
    b = work / "restarted"
    t0 = time.time()
    p = run(base + ["--output", str(b)], work / "first-half.log")
    while p.poll() is None and checkpoint_step(b) < args.steps // 2:
        time.sleep(0.05)
    if p.poll() is not None:
        sys.exit(f"soak: the run ended before the SIGTERM (exit {p.returncode})")
    p.send_signal(signal.SIGTERM)
    sent = time.time()
    rc = p.wait()
    stopped_after = time.time() - sent
    summary = json.loads((b / "summary.json").read_text())
    resume_at = checkpoint_step(b)
    print(f"SIGTERM at ~{time.time() - t0:.1f} s: exit {rc} after {stopped_after:.2f} s, status "
          f"{summary['status']}, step {summary.get('dem_steps')}, checkpoint at step {resume_at}",
          flush=True)
    if rc != 130 or summary["status"] != "interrupted":
        sys.exit("soak: the SIGTERM did not give exit 130 and status \"interrupted\"")
    # 3. Resume to the end.
    rc = run(base + ["--output", str(b), "--restart", str(b)], work / "second-half.log").wait()
    print(f"restarted from step {resume_at}: exit {rc}, {time.time() - t0:.1f} s in all", flush=True)
    if rc != 130:
        sys.exit(f"soak: the restarted run failed (exit {rc}); see {work}/second-half.log")

    # 4. Checks.
    failures = []
    for name in ("pebbles.csv", "checkpoint.dem", "checkpoint.coupling"):
        same = filecmp.cmp(a / name, b / name, shallow=False)
        print(f"  {name}: {'identical' if same else 'DIFFERENT'}")
        if not same:
            failures.append(f"{name} differs")
    for run_dir in (a, b):
        s = json.loads((run_dir / "summary.json").read_text())
        with open(run_dir / "pebbles.csv") as f:
            rows = sum(1 for _ in f) - 1
        if not (s["pebbles"] == rows == args.pebbles and s["pebbles_outside_cavity"] == 0):
            failures.append(f"{run_dir.name}: {rows} rows, summary {s['pebbles']} pebbles, "
                            f"{s['pebbles_outside_cavity']} outside (want {args.pebbles}, 0)")
        if s["dem_steps"] != args.steps:
            failures.append(f"{run_dir.name}: ended at step {s['dem_steps']}, not {args.steps}")
        with open(run_dir / "coupling_log.csv") as f:
            counts = [int(float(r["pebbles"])) for r in csv.DictReader(f)]
        full = [k for k, n in enumerate(counts) if n == args.pebbles]
        drift = full and any(n != args.pebbles for n in counts[full[0]:])
        print(f"  {run_dir.name}: {rows} pebbles, {s['pebbles_outside_cavity']} outside, "
              f"{len(counts)} exchanges logged, count {'DRIFTS' if drift else 'steady'} after "
              f"the fill (exchange {full[0] if full else '-'})")
        if not full or drift:
            failures.append(f"{run_dir.name}: pebble count drifts or never reaches {args.pebbles}")
    print(f"uninterrupted run: {wall_a:.1f} s wall, "
          f"{args.pebbles * args.steps / wall_a:.3g} particle-steps/s (DEM + exchanges)")
    if failures:
        sys.exit("soak: FAILED: " + "; ".join(failures))
    print("soak: PASSED")


if __name__ == "__main__":
    main()
