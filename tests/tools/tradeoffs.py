#!/usr/bin/python3
"""Measured sensitivities of the seed's section 14.3 trade-offs (issue 10, item 8), printed as
Markdown tables.

  /usr/bin/python3 tests/tools/tradeoffs.py [--h5 results/tradeoffs.h5] [--bin PATH/h2vtol]
                                            [--study studies/tradeoffs.toml] [--run]

1. Regression over the design space of studies/tradeoffs.toml (HDF5 of `h2vtol run`, format of
   results/README.md): over the converged designs that pass every criterion (status 0), a
   multiple linear regression of each stored output on the sampled design variables gives
   d(output)/d(variable) with its standard error, and a log-log regression the elasticity
   (% per %) with its standard error. The outputs are deterministic functions of the four
   variables, so the standard errors measure how far the response is from linear (log-linear)
   over the sampled box, not sampling noise.
2. The HDF5 outputs hold no component masses, so these come from central differences (+-5 %)
   of `h2vtol size --json` around the components.toml design (wing 0.8 m2, span 2 m, rotor
   radius 0.25 m, 20 m/s): which mass and power terms move with each variable.
3. Rotor count (14.3.1): rotor.count is an integer field and could be sampled (dist = "choice"),
   but the seed_vtol layout's hover download and rotor clearance are those of five rotors, so the
   count is swept here by `h2vtol size --set` with rotor.layout = "multirotor" (a ring of arms,
   no wing download), at the same rotor radius and at the same total disk area.

--run first writes the HDF5 (h2vtol run STUDY --out H5 --force). Needs h5py and numpy
(Debian's python3).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tomllib

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# The sampled design variables: (path, label, unit).
VARIABLES = [
    ("wing.area_m2", "wing area S", "m2"),
    ("wing.span_m", "wing span b", "m"),
    ("rotor.radius_m", "rotor radius R", "m"),
    ("mission.cruise_speed_m_s", "cruise speed V", "m/s"),
]
# Outputs of the HDF5 regressed on them: (name, label, unit).
OUTPUTS = [
    ("takeoff_mass_kg", "takeoff mass", "kg"),
    ("hover_power_W", "hover power", "W"),
    ("cruise_power_W", "cruise power", "W"),
    ("mission_energy_Wh", "mission energy", "Wh"),
    ("battery_energy_used_Wh", "battery energy", "Wh"),
    ("tank_mass_kg", "tank + H2", "kg"),
]
# The sized battery's charge floor, 1 - battery.depth_of_discharge (set from the study in main).
FLOOR = 0.2
# The design the central differences are taken about (components.toml).
CENTRE = {"wing.area_m2": 0.8, "wing.span_m": 2.0, "rotor.radius_m": 0.25,
          "mission.cruise_speed_m_s": 20.0}


def default_binary():
    env = os.environ.get("H2VTOL")
    if env:
        return env
    p = os.path.join(ROOT, "build/engine/h2vtol")  # the folder .ci/setup builds into
    if os.path.exists(p):
        return p
    return "h2vtol"


def regress(X, y):
    """OLS of y on [1, X]: coefficients and standard errors (without the intercept's)."""
    A = np.column_stack([np.ones(len(y)), X])
    coef, _, _, _ = np.linalg.lstsq(A, y, rcond=None)
    resid = y - A @ coef
    dof = len(y) - A.shape[1]
    s2 = resid @ resid / dof
    cov = s2 * np.linalg.inv(A.T @ A)
    r2 = 1.0 - resid @ resid / ((y - y.mean()) @ (y - y.mean()))
    return coef[1:], np.sqrt(np.diag(cov))[1:], r2


def fmt(v, se):
    """v +- se with the digits the standard error supports (at least 3 significant)."""
    if v == 0.0 and se == 0.0:
        return "0"
    mag = max(abs(v), 1e-300)
    digits = max(3, int(math.floor(math.log10(mag))) - int(math.floor(math.log10(max(se, 1e-300)))) + 2)
    digits = min(digits, 6)
    return f"{v:.{digits}g} ± {se:.2g}"


def regression_table(h5path):
    with h5py.File(h5path, "r") as f:
        status = f["status"][:]
        inputs = {k: f["inputs"][k][:] for k in f["inputs"]}
        outputs = {k: f["outputs"][k][:] for k in f["outputs"]}
        fm = f["failure_modes"][:]
        bit_names = [b.decode() if isinstance(b, bytes) else str(b) for b in f["failure_modes"].attrs["bit_names"]]
        study = f.attrs["study_name"]
        n_all = len(status)
    ok = status == 0
    missing = [p for p, _, _ in VARIABLES if p not in inputs]
    if missing:
        sys.exit(f"{h5path}: not sampled: {', '.join(missing)}")
    X = np.column_stack([inputs[p][ok] for p, _, _ in VARIABLES])
    Xl = np.log(X)
    print(f"### Design-space regression ({study}: {ok.sum()} of {n_all} designs converged and pass "
          f"every criterion)\n")
    counts = {}
    for b, name in enumerate(bit_names):
        c = int(((fm >> b) & 1).astype(bool).sum())
        if c:
            counts[name] = c
    if counts:
        print("Designs left out: " + ", ".join(f"{k} {v}" for k, v in counts.items()) + ".\n")
    means_x = X.mean(axis=0)
    print("| output, unit (mean over the passing designs) | " +
          " | ".join(f"per {lab.split()[-1]} (unit/{vu})" for p, lab, vu in VARIABLES) + " | R² |")
    print("|---|" + "---|" * (len(VARIABLES) + 1))
    elast_rows = []
    for name, label, unit in OUTPUTS:
        y = outputs[name][ok]
        b, se, r2 = regress(X - means_x, y)
        print(f"| {label}, {unit} ({y.mean():.4g}) | " +
              " | ".join(fmt(bi, si) for bi, si in zip(b, se)) + f" | {r2:.4f} |")
        if np.all(y > 0):
            e, ese, r2l = regress(Xl - Xl.mean(axis=0), np.log(y))
            elast_rows.append((label, e, ese, r2l))
    # A mission-sized battery sits on its charge floor by construction; those that fail
    # battery_energy alone fail it by rounding: the slopes with them included, as a check.
    only_battery = (status == 1) & (fm == (1 << bit_names.index("battery_energy")))
    if only_battery.any():
        both = ok | only_battery
        Xb = np.column_stack([inputs[p][both] for p, _, _ in VARIABLES])
        bb, sb, _ = regress(Xb - Xb.mean(axis=0), outputs["takeoff_mass_kg"][both])
        print(f"| takeoff mass, kg, with the {only_battery.sum()} battery_energy-only designs | " +
              " | ".join(fmt(bi, si) for bi, si in zip(bb, sb)) + " | |")
    print("\nSlopes: output unit per variable unit (S m2, b m, R m, V m/s), linear in the four "
          "variables over the box; ± one standard error.\n")
    print("| elasticity (% per %) | " + " | ".join(lab for _, lab, _ in VARIABLES) + " | R² (log) |")
    print("|---|" + "---|" * (len(VARIABLES) + 1))
    for label, e, ese, r2l in elast_rows:
        print(f"| {label} | " + " | ".join(f"{ei:+.3f} ± {si:.3f}" for ei, si in zip(e, ese)) +
              f" | {r2l:.4f} |")
    print("\nBox: " + ", ".join(f"{lab} {inputs[p].min():.3g}-{inputs[p].max():.3g} {u}"
                                 for p, lab, u in VARIABLES) + ".\n")


def size(binary, study, sets):
    cmd = [binary, "size", study, "--json"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if not r.stdout.strip():
        sys.exit(f"{' '.join(cmd)}: {r.stderr.strip()}")
    return json.loads(r.stdout)


MASS_TERMS = [
    ("total", "takeoff"), ("motors", "motors"), ("escs", "ESCs"), ("rotor_blades", "blades"),
    ("wing", "wing"), ("stack", "stack + BoP"), ("battery", "battery"), ("tank", "tank + H2"),
]
POWER_TERMS = [("hover_power_W", "P_hover"), ("cruise_power_W", "P_cruise"),
               ("fuel_cell_rated_power_W", "stack rating")]


def fail_note(d):
    """The failed criteria; a mission-sized battery that sits on its charge floor (its minimum
    state of charge equal to 1 - depth_of_discharge to 1e-9) and fails battery_energy fails it
    by rounding only (the battery is sized to exactly that floor), marked as such."""
    if d["fails"] == "battery_energy" and abs(d["battery_min_state_of_charge"] - FLOOR) < 1e-9:
        return "battery_energy at its sized floor (rounding)"
    return d["fails"]


def terms(d):
    m = d["masses_kg"]
    out = {k: m[k] for k in ("total", "motors", "escs", "rotor_blades", "wing", "battery")}
    out["stack"] = m["fuel_cell"] + m["fuel_cell_balance_of_plant"]
    out["tank"] = m["tank_vessel"] + m["hydrogen"]
    for k, _ in POWER_TERMS:
        out[k] = d[k]
    return out


def central_differences(binary, study, step=0.05):
    centre_sets = [f"{p}={v!r}" for p, v in CENTRE.items()] + ["sizing.tolerance_kg=1e-9"]
    c = size(binary, study, centre_sets)
    if c["status"] != "converged" or c["fails"]:
        sys.exit(f"centre design: {c['status']} {c['fails']}")
    t0 = terms(c)
    print(f"### Central differences (±{step:.0%}) about the components.toml design "
          f"({c['takeoff_mass_kg']:.3f} kg; `h2vtol size --json`)\n")
    print("Each cell: d(term)/d(variable) in g (or W) per 1 % of the variable, i.e. the "
          "elasticity times the term; the takeoff column sums the mass columns.\n")
    cols = [lab for _, lab in MASS_TERMS] + [lab for _, lab in POWER_TERMS]
    print("| variable (centre) | " + " | ".join(f"{c_} g/%" if i < len(MASS_TERMS) else f"{c_} W/%"
                                               for i, c_ in enumerate(cols)) + " | elasticity of takeoff mass |")
    print("|---|" + "---|" * (len(cols) + 1))
    print("| centre values | " + " | ".join(
        f"{t0[k] * 1000:.1f} g" for k, _ in MASS_TERMS) + " | " +
        " | ".join(f"{t0[k]:.1f} W" for k, _ in POWER_TERMS) + " | |")
    for p, lab, unit in VARIABLES:
        v = CENTRE[p]
        res = []
        for f in (1 - step, 1 + step):
            sets = [s for s in centre_sets if not s.startswith(p + "=")] + [f"{p}={v * f!r}"]
            d = size(binary, study, sets)
            res.append((terms(d), d))
        lo, hi = res[0][0], res[1][0]
        fails = {fail_note(r[1]) for r in res if r[1]["fails"]}
        cells = []
        for k, _ in MASS_TERMS:
            cells.append(f"{(hi[k] - lo[k]) * 1000 / (2 * step * 100):+.2f}")
        for k, _ in POWER_TERMS:
            cells.append(f"{(hi[k] - lo[k]) / (2 * step * 100):+.2f}")
        el = (hi["total"] - lo["total"]) / (2 * step) / t0["total"]
        note = f" (fails: {', '.join(sorted(fails))})" if fails else ""
        print(f"| {lab} ({v:g} {unit}){note} | " + " | ".join(cells) + f" | {el:+.3f} |")
    print()


def rotor_count_sweep(binary, study):
    base = [f"{p}={v!r}" for p, v in CENTRE.items()] + ["sizing.tolerance_kg=1e-9"]
    r0 = CENTRE["rotor.radius_m"]
    print("### Rotor count (14.3.1): `h2vtol size --set rotor.count=N --set rotor.layout=...`\n")
    print("multirotor: a ring of N arms (geometry.arm_length_m at least 0.5 m, lengthened to "
          "clear the disks by 5 %; arm mass not modelled), a wing but no wing download. Same "
          "R: every rotor 0.25 m; same disk area: R = 0.25 m sqrt(5 / N).\n")
    print("| layout | N | R m | disk loading N/m2 | takeoff kg | motors g | ESCs g | blades g | "
          "battery g | stack + BoP g | P_hover W | fails |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    rows = [("seed_vtol", 5, r0)]
    for n in (4, 5, 6, 8):
        rows.append(("multirotor", n, r0))
    for n in (4, 6, 8):
        rows.append(("multirotor, same disk area", n, r0 * math.sqrt(5.0 / n)))
    for layout, n, r in rows:
        sets = [s for s in base if not s.startswith("rotor.radius_m=")] + [
            f"rotor.count={n}", f"rotor.radius_m={r!r}"]
        if layout != "seed_vtol":
            arm = max(0.5, 1.05 * r / math.sin(math.pi / n))
            sets += ["rotor.layout=multirotor", f"geometry.arm_length_m={arm!r}"]
        d = size(binary, study, sets)
        t = terms(d)
        print(f"| {layout} | {n} | {r:.4f} | {d['disk_loading_N_m2']:.1f} | {d['takeoff_mass_kg']:.3f} | "
              f"{t['motors'] * 1000:.0f} | {t['escs'] * 1000:.0f} | {t['rotor_blades'] * 1000:.0f} | "
              f"{t['battery'] * 1000:.0f} | {t['stack'] * 1000:.0f} | {d['hover_power_W']:.0f} | "
              f"{fail_note(d) if d['fails'] else '-'} |")
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--h5", default=os.path.join(ROOT, "results", "tradeoffs.h5"))
    ap.add_argument("--study", default=os.path.join(ROOT, "studies", "tradeoffs.toml"))
    ap.add_argument("--bin", default=default_binary(), help="h2vtol binary (default: $H2VTOL, else build/engine/h2vtol, the build of .ci/setup)")
    ap.add_argument("--run", action="store_true", help="run the study first (overwrites --h5)")
    a = ap.parse_args()
    global FLOOR
    with open(a.study, "rb") as f:
        FLOOR = 1.0 - tomllib.load(f).get("battery", {}).get("depth_of_discharge", 1.0)
    if a.run or not os.path.exists(a.h5):
        os.makedirs(os.path.dirname(os.path.abspath(a.h5)), exist_ok=True)
        r = subprocess.run([a.bin, "run", a.study, "--out", a.h5, "--force"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"h2vtol run {a.study}: exit {r.returncode}\n{r.stdout}{r.stderr}")
    regression_table(a.h5)
    central_differences(a.bin, a.study)
    rotor_count_sweep(a.bin, a.study)


if __name__ == "__main__":
    main()
