#!/usr/bin/env python3
"""Compare two run folders' physics outputs byte for byte (see check.sh).

series.csv must be identical; summary.json must be identical after removing the fields that
measure the machine, not the physics. Prints the first difference and exits 1 when they differ.
"""
import json
import sys
from pathlib import Path

# Machine measurements: they change from run to run with the same physics.
MACHINE_KEYS = {
    "wall_time_s", "step_wall_time_s", "particle_steps_per_s", "peak_rss_bytes", "threads",
    "stage_wall_seconds", "heap_bytes", "store_heap_bytes", "estimated_wall_s",
}


# Fields added to summary.json after some baselines were recorded: compared when both runs
# have them, not a difference when only the new run does (runout_p995_m: 2026-12-18;
# method_report.facts.active_wall_particles, SPH's wall particles within reach: 2026-12-18).
ADDED_KEYS = {"runout_p995_m", "active_wall_particles"}


def strip_machine_fields(v):
    if isinstance(v, dict):
        return {k: strip_machine_fields(x) for k, x in v.items() if k not in MACHINE_KEYS}
    if isinstance(v, list):
        return [strip_machine_fields(x) for x in v]
    return v


def physics(summary):
    s = strip_machine_fields(summary)
    # The method report's stage names and facts describe the code's layout; only its physics
    # facts (h, c0, counts) are compared, stage names may be renamed by a refactor.
    rep = s.get("method_report") or {}
    rep.pop("stages", None)
    rep.pop("skipped", None)
    s.pop("allocated_columns", None)
    s.pop("absent_columns", None)
    return s


def first_diff(a, b, path="$"):
    if type(a) is not type(b):
        return f"{path}: {a!r} vs {b!r}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                if k in ADDED_KEYS and k in b:
                    continue
                return f"{path}.{k}: only in {'new' if k in b else 'recorded'}"
            d = first_diff(a[k], b[k], f"{path}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{path}: length {len(a)} vs {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_diff(x, y, f"{path}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{path}: {a!r} vs {b!r}"


def main():
    old, new = Path(sys.argv[1]), Path(sys.argv[2])
    ok = True
    for name in ("exit_code", "series.csv"):
        a, b = old / name, new / name
        if a.read_bytes() != b.read_bytes():
            print(f"  {name} differs ({a} vs {b})")
            ok = False
    sa, sb = old / "summary.json", new / "summary.json"
    if sa.exists() != sb.exists():
        print("  summary.json present in only one run")
        ok = False
    elif sa.exists():
        d = first_diff(physics(json.loads(sa.read_text())), physics(json.loads(sb.read_text())))
        if d:
            print(f"  summary.json: {d}")
            ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
