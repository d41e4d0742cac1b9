#!/usr/bin/env python3
"""A lower bound on the CPU of `sweeps/overnight.toml` on a cheap tier (docs/performance.md, "The
axial-grid tier on the overnight grid"): every run ends after the steady test's three windows of
max(20/f_st, 2L/c), on the default mesh λ(f_st)/n and the axial-grid tier's default step, at a
given speed in particle-steps per second.

    python3 scripts/overnight_bound.py [particle-steps/s (7e7)] [elements per wavelength (20)]
"""
import math
import sys

RATE = float(sys.argv[1]) if len(sys.argv) > 1 else 7.0e7
PER_WAVELENGTH = float(sys.argv[2]) if len(sys.argv) > 2 else 20.0
# The paper's conductor (LGJ-500/45: m = 1.688 kg/m, RTS = 128.1 kN, D = 25 mm, St = 0.2) and the
# surrogates' highest clamp-held frequencies (docs/physics.md §6).
MASS, RTS, D, ST = 1.688, 128_100.0, 0.025, 0.2
DAMPER_TOP_HZ = {"none": None, "FR-3": 66.86, "FR-4": 25.39}
POSITIONS = 11

cpu = 0.0
runs = 0
for span in (200.0, 300.0, 400.0):
    for pct in (15.0, 20.0, 25.0):
        c = math.sqrt(pct / 100.0 * RTS / MASS)
        for k in range(25):
            f = ST * (1.0 + 0.25 * k) / D
            for damper, count in (("none", 1), ("FR-3", POSITIONS), ("FR-4", POSITIONS)):
                dx = c / f / PER_WAVELENGTH
                particles = math.ceil(span / dx) + 1
                # The axial-grid default step: 0.45 of Δx/c, a 20th of the period, a 60th of the
                # dampers' top clamp-held period.
                dt = min(0.45 * (span / (particles - 1)) / c, 1.0 / (20.0 * f))
                if DAMPER_TOP_HZ[damper]:
                    dt = min(dt, 1.0 / (60.0 * DAMPER_TOP_HZ[damper]))
                simulated = 3.0 * max(20.0 / f, 2.0 * span / c)
                cpu += count * particles * simulated / dt / RATE
                runs += count
print(f"{runs} runs, three windows each, λ/{PER_WAVELENGTH:g}, {RATE:.2e} particle-steps/s: "
      f"{cpu:.0f} CPU-s = {cpu / 60:.1f} CPU-minutes")
