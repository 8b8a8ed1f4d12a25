#!/usr/bin/env python3
"""Wave and cost table of landslide run folders (used for crates/sph/WATER_RESULTS.md).

usage: wave_table.py RUN_DIR [RUN_DIR ...]

For each run folder: particles, steps, wall time, particle-steps/s (summary.json); at each
profile time of free_surface.csv the deepest trough and the highest crest (eta, x) and the
the same on the profile smoothed over SMOOTH_BINS bins, the
sand's centre of mass and front (series.csv, the row nearest that time). Then, for each pair of
consecutive folders (coarse first), the self-convergence of the profiles: the RMS and the
largest |eta_a - eta_b| over the bins where both have water, and the trough's change.
Reads only what the run wrote; computes no physics.
"""
import csv
import json
import math
import sys


def profiles(run):
    with open(f"{run}/free_surface.csv") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    times = [float(h.split("t=")[1]) for h in head[1:]]
    xs = [float(r[0]) for r in rows[1:]]
    cols = {}
    for k, t in enumerate(times):
        cols[t] = [float(r[k + 1]) if r[k + 1] not in ("", "nan") else None for r in rows[1:]]
    return xs, cols


SMOOTH_BINS = 5  # 0.1 m at the cases' 0.02 m bins: the trough of the wave, not of a splash


def smoothed(xs, col):
    """Running mean over SMOOTH_BINS bins (bins without water are skipped)."""
    out = []
    k = SMOOTH_BINS // 2
    for i, x in enumerate(xs):
        w = [e for e in col[max(0, i - k):i + k + 1] if e is not None]
        out.append((sum(w) / len(w), x) if len(w) == SMOOTH_BINS else None)
    return [p for p in out if p is not None]


def series_at(run, t):
    with open(f"{run}/series.csv") as f:
        rows = list(csv.DictReader(f))
    best = min(rows, key=lambda r: abs(float(r["time_s"]) - t))
    return best


def main(runs):
    data = []
    for run in runs:
        s = json.load(open(f"{run}/summary.json"))
        xs, cols = profiles(run)
        print(f"## {run}")
        print(
            f"dp {s['dp_m']} m, {s['particles']} particles, {s['steps']} steps to "
            f"{s['simulated_time_s']:.3f} s ({s['stop_reason']}), wall {s['wall_time_s']:.1f} s, "
            f"{s['particle_steps_per_s']:.3e} particle-steps/s on {s['threads']} threads"
        )
        print(f"runout {s['runout_m']:.4f} m, front {s['front_position_m']:.4f} m, "
              f"sliding time {s['sliding_time_s']:.3f} s")
        w = s.get("wave")
        if w:
            mt, mc = w["max_trough"], w["max_crest"]
            print(f"whole run: deepest trough {mt['eta_m']*100:.2f} cm at x {mt['x_m']:.2f} m, "
                  f"t {mt['time_s']:.2f} s; highest crest {mc['eta_m']*100:.2f} cm at x "
                  f"{mc['x_m']:.2f} m, t {mc['time_s']:.2f} s")
        for t, col in cols.items():
            if t == 0:
                continue
            pts = [(e, x) for e, x in zip(col, xs) if e is not None]
            tr = min(pts)
            cr = max(pts)
            sm = smoothed(xs, col)
            st, sc = min(sm), max(sm)
            r = series_at(run, t)
            cx = float(r["centre_x_m"]) if "centre_x_m" in r else float("nan")
            cy = float(r["centre_y_m"]) if "centre_y_m" in r else float("nan")
            print(f"t {t}: trough {tr[0]*100:.2f} cm at x {tr[1]:.2f} m, crest {cr[0]*100:.2f} cm "
                  f"at x {cr[1]:.2f} m; smoothed over {SMOOTH_BINS} bins: trough {st[0]*100:.2f} cm at "
                  f"x {st[1]:.2f} m, crest {sc[0]*100:.2f} cm at x {sc[1]:.2f} m; sand centre ({cx:.3f}, {cy:.3f}) m, front "
                  f"{float(r['front_m']):.3f} m")
        data.append((run, xs, cols))
        print()
    for (ra, xa, ca), (rb, xb, cb) in zip(data, data[1:]):
        print(f"## {ra} vs {rb}")
        for t in ca:
            if t == 0 or t not in cb:
                continue
            a = dict(zip(xa, ca[t]))
            b = dict(zip(xb, cb[t]))
            d = [a[x] - b[x] for x in a if x in b and a[x] is not None and b[x] is not None]
            rms = math.sqrt(sum(e * e for e in d) / len(d))
            print(f"t {t}: {len(d)} common bins, RMS |d eta| {rms*100:.2f} cm, "
                  f"max {max(abs(e) for e in d)*100:.2f} cm")
        print()


if __name__ == "__main__":
    main(sys.argv[1:])
