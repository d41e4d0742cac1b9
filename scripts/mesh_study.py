#!/usr/bin/env python3
"""`make study`: speed against error over element length. The paper's span at the 16 Hz and 36 Hz
conditions (U = 2 and 4.5 m/s), element lengths 1, 0.5, 0.25 and 0.125 m, each started on its
Strouhal mode at the energy-balance amplitude (the default start, docs/physics.md §2.3) at 0.8 of
each mesh's stability limit and run to steady (at most 300 s). Errors of the energy-equivalent
amplitude a_eq and of the frequency against the finest mesh, wall time, and the observed order of
convergence p = log2((q_4h − q_2h)/(q_2h − q_h)) from each three consecutive meshes."""
import json
import math
import subprocess
import sys

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/aeolian"
MESHES = [1.0, 0.5, 0.25, 0.125]

# The paper scene without its fixed step (so each mesh runs at 0.8 of its own limit) and without
# its impulse start (so the default Strouhal start applies).
text = open("examples/paper.toml").read()
text = text.replace("step_s = 1.0e-4\n", "")
text = text.replace('[initial]\nkind = "impulse"\nforce_n = 100.0\nduration_s = 1.0e-4\n', "")
open("target/mesh_study.toml", "w").write(text)


def run(u, dx):
    cmd = [BIN, "run", "target/mesh_study.toml", "--json",
           "--set", f"wind.speed_mps={u}", "--set", f"mesh.element_length_m={dx}",
           "--set", "time.duration_s=300", "--set", "time.stop_when_steady=true"]
    p = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if p.returncode not in (0, 1):
        sys.exit(f"{' '.join(cmd)} failed: {p.stderr}")
    return json.loads(p.stdout)


def order(q):
    """Observed orders from each three consecutive values (coarse to fine)."""
    out = []
    for a, b, c in zip(q, q[1:], q[2:]):
        d1, d2 = a - b, b - c
        out.append(math.log2(abs(d1 / d2)) if d2 != 0 and d1 != 0 else float("nan"))
    return out


print("| U (m/s) | f_st (Hz) | Δx (m) | Δt (s) | start mode | a_eq (mm) | vs finest | span max (mm) | frequency (Hz) | vs finest | stop | sim. time (s) | wall (s) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
orders = []
for u in [2.0, 4.5]:
    runs = {dx: run(u, dx) for dx in MESHES}
    ref = runs[MESHES[-1]]
    for dx in MESHES:
        o = runs[dx]
        print(f"| {u} | {o['strouhal_frequency_hz']:.1f} | {dx} | {o['dt_s']:.2e} | {o.get('start_mode')} "
              f"| {o['amplitude_m'] * 1e3:.3f} | {100 * (o['amplitude_m'] / ref['amplitude_m'] - 1):+.2f} % "
              f"| {o['amplitude_max_m'] * 1e3:.2f} | {o['frequency_hz']:.4f} "
              f"| {100 * (o['frequency_hz'] / ref['frequency_hz'] - 1):+.3f} % | {o['stop_reason']} "
              f"| {o['time_s']:.1f} | {o['wall_s']:.1f} |")
    pa = order([runs[dx]["amplitude_m"] for dx in MESHES])
    pf = order([runs[dx]["frequency_hz"] for dx in MESHES])
    orders.append((u, pa, pf))
print()
print("| U (m/s) | observed order, a_eq (1–0.5–0.25, 0.5–0.25–0.125 m) | observed order, frequency |")
print("|---|---|---|")
for u, pa, pf in orders:
    print(f"| {u} | {', '.join(f'{p:.2f}' for p in pa)} | {', '.join(f'{p:.2f}' for p in pf)} |")
