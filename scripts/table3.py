#!/usr/bin/env python3
"""`make run`: the paper's six Table III conditions (bare span, U = 2 ... 4.5 m/s) on the embedded
default scene examples/paper.toml, our amplitudes beside the paper's. Standard library only."""
import json
import subprocess
import sys
import time

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/aeolian"
OUT = sys.argv[2] if len(sys.argv) > 2 else "results/table3"
PAPER_MM = {2.0: 8.5, 2.5: 9.3, 3.0: 10.8, 3.5: 13.5, 4.0: 18.5, 4.5: 22.6}

print("Table III: LGJ-500/45 (paper preset, D = 25 mm), 300 m span, 18 % RTS, 1 m elements, dt = 1e-4 s,")
print("paper's impulse start, run until steady (at most 2500 s). Amplitudes zero-to-peak, mm.")
print(f"{'U m/s':>6} {'f_st Hz':>8} {'span max':>9} {'mid-span':>9} {'f Hz':>8} {'steady s':>9} {'wall s':>7} {'paper':>6}")
stand_ins = set()
for u, paper in PAPER_MM.items():
    cmd = [BIN, "run", "examples/paper.toml", "--json", "--out", f"{OUT}/U{u}",
           "--set", f"wind.speed_mps={u}", "--set", "time.duration_s=2500", "--set", "time.stop_when_steady=true"]
    t0 = time.time()
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode not in (0, 1):
        sys.exit(f"aeolian failed: {res.stderr}")
    o = json.loads(res.stdout)
    stand_ins.update(o["stand_ins"])
    st = f"{o['steady_time_s']:.0f}" if o["steady"] else "no"
    f = o["frequency_hz"] or float("nan")
    print(f"{u:>6.1f} {o['strouhal_frequency_hz']:>8.2f} {o['amplitude_max_m']*1e3:>9.2f} {o['amplitude_midspan_m']*1e3:>9.2f} "
          f"{f:>8.3f} {st:>9} {o['wall_s']:>7.1f} {paper:>6.1f}")
for s in sorted(stand_ins):
    print(f"stand-in: {s}")
print(f"histories and summaries: {OUT}/")
