#!/usr/bin/env python3
"""`make study` (second part): the speed-against-error map of the axial tiers (docs/performance.md).

For plane and sagged spans (300 m at 18 % RTS, 200 m at 25 %, 500 m at 15 %) at three wind speeds,
each tier (`model.axial = "dynamic"` and `"quasi-static"`) at two mesh sizes (λ/10 and λ/20 at
f_st), against the most complete model on the same scene (3-D, gravity, dynamic axial, the
finest mesh, λ/40): steady amplitude (a_eq, `amplitude_m`) error, frequency error, wall time, and the `auto`
choice that follows (the string tier for a kind of scene where every row of it is within 1 % in
amplitude and frequency). Every run starts on its Strouhal mode at the energy-balance amplitude (the
default start) and runs until steady or
`--duration` s. The sagged runs have `wind.drag_coefficient = 0` (the string tier models the
vertical plane only, so the lateral drag is left out of every sagged run, the reference's
included).

Then the damped spans: the two tiers on plane spans of 200-400 m with an FR-3 or FR-4 at each
end (two positions each) at 1.5, 3 and 5 m/s, each on its default mesh and step, the string tier
against the particle chain.

Every run is cached by its scene text (`target/tier_study_cache.jsonl`), so an interrupted study
resumes where it stopped.

    python3 scripts/tier_study.py target/release/aeolian [--quick] [--duration S]

`--quick`: one wind speed (2 m/s), the λ/10 mesh only and a λ/20 reference: minutes, not hours.
"""
import math
import os
import sys

from study_runs import PAPER_SPAN, Runs, num

args = [a for a in sys.argv[1:] if not a.startswith("--")]
BIN = args[0] if args else "target/release/aeolian"
QUICK = "--quick" in sys.argv
DURATION = 300.0
if "--duration" in sys.argv:
    DURATION = float(sys.argv[sys.argv.index("--duration") + 1])

RTS, MASS, D, ST = 128_100.0, 1.688, 0.03, None  # the paper's LGJ-500/45
SPANS = [(300.0, 18.0), (200.0, 25.0), (500.0, 15.0)]
WINDS = [2.0] if QUICK else [1.5, 2.0, 3.0]
MESHES = [10] if QUICK else [10, 20]
REF_MESH = 20 if QUICK else 40


def scene(length, pct, u, sagged, axial, per_wavelength, mode, f_st):
    c = math.sqrt(pct / 100.0 * RTS / MASS)
    dx = c / f_st / per_wavelength
    span = f"length_m = {length}\ntension_pct_rts = {pct}\n" + ("gravity = true\n" if sagged else "")
    wind = f"speed_mps = {u}\n" + ("drag_coefficient = 0.0\n" if sagged else "")
    return (
        f'[conductor]\npreset = "LGJ-500/45-paper"\n[span]\n{span}[mesh]\nelement_length_m = {dx:.6f}\n'
        f'[time]\nduration_s = {DURATION}\nstop_when_steady = true\n[wind]\n{wind}'
        f'[model]\naxial = "{axial}"\n[initial]\nkind = "strouhal"\n'
    )


# Every run's summary is kept by its scene text, so an interrupted study resumes where it stopped.
RUNS = Runs(BIN, os.environ.get("TIER_STUDY_CACHE", "target/tier_study_cache.jsonl"),
            os.environ.get("TIER_STUDY_TOML", "target/tier_study.toml"))


def run(text):
    return RUNS.run(text)["summary"]


def strouhal(u):
    # f_st from the solver itself (a run of one step's worth).
    o = run(scene(300.0, 18.0, u, False, "dynamic", 10, 1, 10.0).replace(f"duration_s = {DURATION}", "duration_s = 0.001"))
    return o["strouhal_frequency_hz"]


rows = []
auto = {}
for length, pct in SPANS:
    c = math.sqrt(pct / 100.0 * RTS / MASS)
    for u in WINDS:
        f_st = strouhal(u)
        mode = max(1, round(2.0 * length * f_st / c))
        # The reference on the finest mesh whose static solve converges (the dynamic relaxation
        # of a long span on a fine mesh can run out of its step budget): λ/40, else λ/30, else λ/20.
        for ref_mesh in [m for m in (40, 30, 20) if m <= REF_MESH]:
            ref = run(scene(length, pct, u, True, "dynamic", ref_mesh, mode, f_st))
            if ref.get("status") == "ok":
                break
        for sagged in [False, True]:
            kind = ("sagged" if sagged else "plane", length, pct)
            for axial in ["dynamic", "quasi-static"]:
                for n in MESHES:
                    o = run(scene(length, pct, u, sagged, axial, n, mode, f_st))
                    ea = 100 * (num(o, "amplitude_m") / num(ref, "amplitude_m") - 1)
                    ef = 100 * (num(o, "frequency_hz") / num(ref, "frequency_hz") - 1)
                    ok = o.get("status") == "ok" and ref.get("status") == "ok" and not math.isnan(ea + ef)
                    rows.append((kind[0], length, pct, u, f_st, axial, n, num(o, "dt_s"),
                                 num(o, "amplitude_m", 1e3), ea, num(o, "frequency_hz"), ef,
                                 num(o, "wall_s"), o.get("stop_reason"), num(ref, "amplitude_m", 1e3),
                                 num(ref, "wall_s"), o.get("status"), ref.get("status"),
                                 num(o, "amplitude_max_m") / num(o, "amplitude_m"), ref_mesh))
                    if axial == "quasi-static":
                        within = ok and abs(ea) <= 1.0 and abs(ef) <= 1.0
                        auto[kind] = auto.get(kind, True) and within
                    print(rows[-1], file=sys.stderr, flush=True)

print("| span | L (m) | % RTS | U (m/s) | f_st (Hz) | tier | λ/Δx | Δt (s) | status | a_eq (mm) | vs reference | span max / a_eq | frequency (Hz) | vs reference | wall (s) | stop | reference λ/Δx | reference a_eq (mm) | reference wall (s) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    status = r[16] if r[17] == "ok" else f"{r[16]} (reference {r[17]})"
    print(f"| {r[0]} | {r[1]:.0f} | {r[2]:.0f} | {r[3]} | {r[4]:.1f} | {r[5]} | {r[6]} | {r[7]:.2e} | {status} | {r[8]:.2f} | {r[9]:+.2f} % | {r[18]:.2f} | {r[10]:.3f} | {r[11]:+.3f} % | {r[12]:.2f} | {r[13]} | {r[19]} | {r[14]:.2f} | {r[15]:.1f} |")
print()
print("| span | L (m) | % RTS | `auto` |")
print("|---|---|---|---|")
for (kind, length, pct), within in auto.items():
    print(f"| {kind} | {length:.0f} | {pct:.0f} | {'quasi-static' if within else 'dynamic'} |")

# Damped spans: the two tiers on the same plane scene with a surrogate damper at each end (the
# paper's self-damping law and wind), each on its default mesh (λ/20) and step, the Strouhal start,
# until steady or 100 s: the string tier's error against the particle chain, by amplitude.
if QUICK:
    sys.exit(0)
DAMPED = PAPER_SPAN + """[time]
duration_s = 100.0
stop_when_steady = true
[initial]
kind = "strouhal"
[[dampers]]
type = "{d}"
position_m = {x}
mirror = true
[model]
axial = "{ax}"
"""
damped = []
for L, p in [(200.0, 25.0), (300.0, 20.0), (400.0, 15.0)]:
    for u in [1.5, 3.0, 5.0]:
        for d, x in [("FR-3", 0.5), ("FR-3", 2.0), ("FR-4", 1.0), ("FR-4", 3.0)]:
            res = {ax: RUNS.run(DAMPED.format(length=L, pct=p, u=u, d=d, x=x, ax=ax)) for ax in ["dynamic", "quasi-static"]}
            o, s = res["dynamic"]["summary"], res["quasi-static"]["summary"]
            ea = 100 * (num(s, "amplitude_m") / num(o, "amplitude_m") - 1)
            ef = 100 * (num(s, "frequency_hz") / num(o, "frequency_hz") - 1)
            damped.append((L, p, u, f"{d} at {x} m", num(o, "amplitude_m", 1e3), ea, ef, o.get("stop_reason"),
                           s.get("stop_reason"), res["dynamic"]["cpu_s"], res["quasi-static"]["cpu_s"]))
            print(damped[-1], file=sys.stderr, flush=True)
print()
print("| L (m) | % RTS | U (m/s) | damper | a_eq, particle chain (mm) | string tier vs chain | frequency vs chain | stop (chain, string) | CPU (s) (chain, string) |")
print("|---|---|---|---|---|---|---|---|---|")
for L, p, u, d, a, ea, ef, s1, s2, c1, c2 in damped:
    print(f"| {L:.0f} | {p:.0f} | {u} | {d} | {a:.3f} | {ea:+.2f} % | {ef:+.3f} % | {s1}, {s2} | {c1:.1f}, {c2:.1f} |")
within = [r for r in damped if abs(r[5]) <= 1.0 and abs(r[6]) <= 1.0]
print()
print(f"Within 1 % in amplitude and frequency: {len(within)} of {len(damped)}; CPU, all together: "
      f"{sum(r[9] for r in damped):.0f} s (chain) against {sum(r[10] for r in damped):.0f} s (string).")
