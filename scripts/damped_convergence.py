#!/usr/bin/env python3
"""`make study`: the damped amplitude's refinement study (docs/validation.md, "Damped spans at the
default settings"). For each case, a damper mirrored at x_d from both clamps, started on the
Strouhal mode at the energy-balance amplitude and run to steady:

- `before`: the settings that were the default before the damped default existed: the particle
  chain (`model.axial = "dynamic"`) on elements of λ/20, the count rounded up, dampers wherever
  they fall between particles;
- `default`: the scene as a user writes it (no `[mesh]`, no `[model]`): with dampers, λ/80 with
  every damper on a particle, on the axial-grid tier;
- `reference`: the particle chain (`dynamic`) on λ/160 with every damper on a particle.

The error of a_eq and of the clamp strain of `before` and `default` against `reference`, CPU
(wall) seconds of each, and the order of the two positions per damper in each column.

    python3 scripts/damped_convergence.py target/release/aeolian [--quick | --winds W,W...]

`--winds 2.0,1.5` runs only the cases at those winds (2.0 is the paper span's).
`--quick` runs only the paper span's four cases (a few minutes on two cores); the whole study
takes about an hour there (the references on the 400 m span at 5 m/s, some 20 000 particles at
3.6 µs, take most of it)."""
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

BIN = sys.argv[1] if len(sys.argv) > 1 and not sys.argv[1].startswith("--") else "target/release/aeolian"
QUICK = "--quick" in sys.argv

SCENE = """[conductor]
preset = "LGJ-500/45-paper"
[span]
length_m = {length}
tension_pct_rts = 18.0
[time]
duration_s = 2500.0
stop_when_steady = true
[wind]
model = "scanlan"
speed_mps = {wind}
[self_damping]
law = "paper"
h_c = 1000.0
[initial]
kind = "strouhal"
[[dampers]]
type = "{damper}"
position_m = {pos}
mirror = true
"""

# (span m, wind m/s, positions m)
SPANS = [(300.0, 2.0, [1.0, 2.0])]
if not QUICK:
    SPANS += [(400.0, w, [1.3, 2.1]) for w in (1.5, 3.0, 5.0)]
if "--winds" in sys.argv:
    WINDS = [float(w) for w in sys.argv[sys.argv.index("--winds") + 1].split(",")]
    SPANS = [(300.0, 2.0, [1.0, 2.0])] + [(400.0, w, [1.3, 2.1]) for w in (1.5, 3.0, 5.0)]
    SPANS = [s for s in SPANS if s[1] in WINDS]
DAMPERS = ["FR-3", "FR-4"]

os.makedirs("target/damped_convergence", exist_ok=True)


def scene_file(length, wind, damper, pos):
    path = f"target/damped_convergence/{int(length)}-{wind}-{damper}-{pos}.toml"
    with open(path, "w") as f:
        f.write(SCENE.format(length=length, wind=wind, damper=damper, pos=pos))
    return path


def run(path, *sets):
    cmd = [BIN, "run", path, "--json"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if p.returncode not in (0, 1):
        sys.exit(f"{' '.join(cmd)} failed: {p.stderr}")
    o = json.loads(p.stdout)
    if o.get("status") != "ok" or not o.get("steady"):
        print(f"note: {' '.join(cmd)}: status {o.get('status')}, stop {o.get('stop_reason')}", file=sys.stderr)
    return o


def cases():
    for length, wind, positions in SPANS:
        for damper in DAMPERS:
            for pos in positions:
                yield length, wind, damper, pos


def main():
    rows = []
    work = list(cases())

    def job(case):
        length, wind, damper, pos = case
        path = scene_file(length, wind, damper, pos)
        default = run(path)
        # λ(f_st) = c/f_st, with c = 2L·Δf from the mode spacing the run reports.
        lam = 2.0 * length * default["mode_spacing_hz"] / default["strouhal_frequency_hz"]
        before_n = math.ceil(length / (lam / 20.0))
        before = run(path, 'model.axial="dynamic"', f"mesh.element_length_m={length / before_n!r}")
        reference = run(path, "mesh.elements_per_wavelength=160", 'model.axial="dynamic"')
        return case, before, default, reference

    with ThreadPoolExecutor(max_workers=2) as ex:
        for r in ex.map(job, work):
            rows.append(r)
            print(".", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)

    def err(a, b):
        return 100.0 * (a / b - 1.0)

    def rng(o):
        lo, hi = o["bending_strain_pp_range"]
        return f"{lo * 1e6:.3f}–{hi * 1e6:.3f}"

    print("| span, wind | damper at x_d | before: a_eq (mm) | error | strain error | CPU (s) | default: a_eq (mm) | error | strain error | strain range (µε) | stop | Δx (m) | CPU (s) | reference: a_eq (mm) | strain (µε) | range (µε) | stop | span max / a_eq | CPU (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    worst = 0.0
    for case, before, default, ref in rows:
        length, wind, damper, pos = case
        ea = err(default["amplitude_m"], ref["amplitude_m"])
        es = err(default["bending_strain_pp"], ref["bending_strain_pp"])
        worst = max(worst, abs(ea), abs(es))
        print(f"| {length:.0f} m, {wind} m/s | {damper} {pos} m "
              f"| {before['amplitude_m'] * 1e3:.4f} | {err(before['amplitude_m'], ref['amplitude_m']):+.1f} % "
              f"| {err(before['bending_strain_pp'], ref['bending_strain_pp']):+.1f} % | {before['wall_s']:.2f} "
              f"| {default['amplitude_m'] * 1e3:.4f} | {ea:+.2f} % | {es:+.2f} % | {rng(default)} | {default['stop_reason']} "
              f"| {default['element_length_m']:.4f} "
              f"| {default['wall_s']:.2f} | {ref['amplitude_m'] * 1e3:.4f} | {ref['bending_strain_pp'] * 1e6:.3f} "
              f"| {rng(ref)} | {ref['stop_reason']} "
              f"| {ref['amplitude_max_m'] / ref['amplitude_m']:.2f} | {ref['wall_s']:.1f} |")
    print()
    print(f"worst |error| of the default, a_eq or strain: {worst:.2f} %")
    cpu_before = sum(r[1]["wall_s"] for r in rows)
    cpu_default = sum(r[2]["wall_s"] for r in rows)
    print(f"CPU of the default against before, all cases: {cpu_default:.1f} s / {cpu_before:.1f} s = {cpu_default / cpu_before:.2f}")
    # The ranking of the two positions per damper (lower a_eq ranks first) in each column.
    print()
    print("| span, wind | damper | lower a_eq at: before | default | reference |")
    print("|---|---|---|---|---|")
    flips = 0
    groups = {}
    for case, before, default, ref in rows:
        length, wind, damper, pos = case
        groups.setdefault((length, wind, damper), []).append((pos, before, default, ref))
    for (length, wind, damper), g in groups.items():
        best = [min(g, key=lambda r: r[k]["amplitude_m"])[0] for k in (1, 2, 3)]
        flips += best[1] != best[2]
        print(f"| {length:.0f} m, {wind} m/s | {damper} | {best[0]} m | {best[1]} m | {best[2]} m |")
    print()
    print(f"rankings of the default that differ from the reference's: {flips}")


if __name__ == "__main__":
    main()
