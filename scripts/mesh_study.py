#!/usr/bin/env python3
"""`make study`: speed against error. Amplitude, frequency and wall time for element lengths 1, 0.5
and 0.25 m on the 16 Hz and 36 Hz conditions (U = 2 and 4.5 m/s), each started on the Strouhal
mode and run to steady state; errors against the finest mesh."""
import json
import subprocess
import sys

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/aeolian"
rows = []
for u, mode in [(2.0, 82), (4.5, 185)]:
    runs = {}
    for dx in [1.0, 0.5, 0.25]:
        # Default step: 0.8 of each mesh's stability limit.
        cmd = [BIN, "run", "examples/paper.toml", "--json", "--set", f"wind.speed_mps={u}", "--set", f"mesh.element_length_m={dx}",
               "--set", "initial.kind=\"mode\"", "--set", f"initial.mode={mode}", "--set", "initial.amplitude_m=0.01",
               "--set", "time.duration_s=1500", "--set", "time.stop_when_steady=true"]
        text = open("examples/paper.toml").read().replace("step_s = 1.0e-4\n", "")
        open("target/mesh_study.toml", "w").write(text)
        cmd[2] = "target/mesh_study.toml"
        o = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=False).stdout)
        runs[dx] = o
    ref = runs[0.25]
    for dx, o in runs.items():
        rows.append((u, o["strouhal_frequency_hz"], dx, o["dt_s"], o["amplitude_max_m"] * 1e3,
                     100 * (o["amplitude_max_m"] / ref["amplitude_max_m"] - 1), o["frequency_hz"],
                     100 * (o["frequency_hz"] / ref["frequency_hz"] - 1), o["wall_s"], o["steady"]))
print("| U (m/s) | f_st (Hz) | Δx (m) | Δt (s) | span-max amplitude (mm) | vs finest | frequency (Hz) | vs finest | wall (s) | steady |")
print("|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r[0]} | {r[1]:.0f} | {r[2]} | {r[3]:.2e} | {r[4]:.2f} | {r[5]:+.1f} % | {r[6]:.3f} | {r[7]:+.2f} % | {r[8]:.1f} | {r[9]} |")
