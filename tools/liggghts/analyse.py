#!/usr/bin/env python3
"""Discharge curve, steady rate (least squares between 20 % and 80 % discharged, as siloscope's
probes::steady_rate), settled bulk density and speed from a LIGGGHTS log written by a make_deck.py deck.

Usage: analyse.py OUTDIR/log.liggghts PRESET.toml [--csv OUT.csv]
"""
import math
import sys
import tomllib


def main():
    log, preset = sys.argv[1], sys.argv[2]
    with open(preset, "rb") as f:
        p = tomllib.load(f)["particles"]
    r = p["shape"]["radius_m"]
    m = p["density_kg_m3"] * 4.0 / 3.0 * math.pi * r**3
    runs, cur, loops = [], None, []
    for line in open(log):
        w = line.split()
        if w[:2] == ["Step", "Time"]:
            cur = []
            runs.append(cur)
            continue
        if line.startswith("Loop time of"):
            # Loop time of T on 1 procs for N steps with A atoms
            loops.append((float(w[3]), int(w[8])))
            cur = None
            continue
        if cur is not None and len(w) >= 7:
            try:
                cur.append([float(x) for x in w[:7]])
            except ValueError:
                pass
    settle, discharge = runs[0], runs[1]
    n0 = settle[-1][2]
    rho_b = settle[-1][5]
    t0 = discharge[0][1]
    total = n0 * m
    series = [(row[1] - t0, (n0 - row[2]) * m) for row in discharge]
    pts = [(t, mo) for t, mo in series if 0.2 * total <= mo <= 0.8 * total]
    print(f"particles {n0:.0f}, mass {total:.4f} kg, settled bulk density {rho_b:.1f} kg/m3")
    if len(pts) >= 3:
        n = len(pts)
        mt = sum(t for t, _ in pts) / n
        mm = sum(mo for _, mo in pts) / n
        sxy = sum((t - mt) * (mo - mm) for t, mo in pts)
        sxx = sum((t - mt) ** 2 for t, _ in pts)
        syy = sum((mo - mm) ** 2 for _, mo in pts)
        rate = sxy / sxx
        r2 = sxy * sxy / (sxx * syy)
        print(f"steady rate {rate:.4f} kg/s (R2 {r2:.5f}, {n} samples between 20 and 80 %)")
    # speed of the settle run (all particles present): particle-steps per second
    if loops:
        t, steps = loops[0]
        print(f"settle run: {steps} steps with {n0:.0f} particles in {t:.1f} s = {n0 * steps / t:.3e} particle-steps/s")
    # speed over a window of the discharge run, from the thermo CPU column (steps x atoms / CPU s)
    if "--window" in sys.argv:
        t_a, t_b = (float(x) for x in sys.argv[sys.argv.index("--window") + 1].split(":"))
        rows = [row for row in discharge if t_a <= row[1] - t0 <= t_b]
        ps = sum(0.5 * (a[2] + b[2]) * (b[0] - a[0]) for a, b in zip(rows, rows[1:]))
        cpu = rows[-1][6] - rows[0][6]
        print(f"discharge {t_a}..{t_b} s: {rows[-1][0] - rows[0][0]:.0f} steps, {ps:.3e} particle-steps in {cpu:.1f} s = {ps / cpu:.3e} particle-steps/s")
    if "--csv" in sys.argv:
        with open(sys.argv[sys.argv.index("--csv") + 1], "w") as f:
            f.write("t_s,mass_out_kg\n")
            for t, mo in series:
                f.write(f"{t},{mo}\n")


if __name__ == "__main__":
    main()
