#!/usr/bin/python3
"""A numpy port, vectorised over samples, of what `h2vtol run` computes per sample for
studies/baseline.toml (reliability) and studies/design_space.toml (design_space).

The formulas follow, line for line and in the C++'s order of operations, the code the two
studies' configurations reach (everything else -- polarization curves, component sizing,
recharging, loiter on the wing, per-litre tanks, coaxial layouts -- is not reached and not
ported):

  models/src/mission.cpp      mission_powers, account_mission, fill_power, judge_battery
  models/src/rotor.cpp        vertical_flight_power (hover, eq. 7-11)
  models/src/wing.cpp         wing_level_flight (eq. 14-17, lift_coefficient_mode = "required")
  models/src/fuel_cell.cpp    fuel_cell_operating_point, model = "constant" (eq. 53, 55)
  models/src/storage.cpp      size_tank, tank_model = "gravimetric" (eq. 59)
  models/src/components.cpp   component_breakdown (all zero here), min_hub_spacing_m (seed_vtol)
  models/src/sizing.cpp       fixed_mass_kg, mass_breakdown, size_aircraft (fixed point, with the
                              bracketed fallback), models/numerics fixed_point.hpp, root_finding.hpp
  engine/evaluation/src/sample.cpp    fly_design, size_design, judge, guard_finite
  engine/evaluation/src/criteria.cpp  evaluate_criteria

The random inputs use numpy's own Generator (PCG64) and numpy's distributions (normal,
triangular, lognormal, weibull, choice, uniform; the truncated normal by rejection from
numpy's normal, which is exact): the same distributions as h2vtol, independent draws, not
h2vtol's streams. design_space.toml asks h2vtol for a Latin hypercube; the port draws plain
Monte Carlo (same marginals, independent fields): the means agree, the port's are only
noisier.

Usage:
  numpy_port.py [--study baseline|design_space] [--samples N] [--seed S] [--block B]
                [--h2vtol BIN] [--check FILE.h5] [--time] [--json FILE]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

# ---------------------------------------------------------------------------------------------
# Constants (models/include/h2vtol/models/constants.hpp, units.hpp)
G = 9.81                       # kGravity_m_s2
PI = 3.14159265358979323846    # kPi
J_PER_WH = 3600.0              # kJoulePerWh
LHV_J_KG = 33330.0 * 3600.0    # kLhvH2_J_kg (fuel_cell.basis = "lhv", the default)
MARGINLESS = 1e-6              # kMarginlessFailure (criteria.hpp)
RHO = 1.225                    # isa_atmosphere at altitude 0, isa_offset 0: 1.225 (p/p0)(T0/T)

OUTPUTS = ["takeoff_mass_kg", "hydrogen_loaded_kg", "hydrogen_used_kg", "hydrogen_margin_kg",
           "mission_energy_Wh", "hover_power_W", "cruise_power_W", "peak_power_W",
           "battery_energy_used_Wh", "thrust_to_weight", "tank_mass_kg", "mission_time_min"]
BIT_NAMES = ["hydrogen", "power", "battery_energy", "thrust_to_weight", "stall", "wind", "sizing",
             "input_out_of_range", "fuel_cell_curve", "transition_altitude_loss",
             "transition_pitch", "transition_saturation", "transition_not_reached",
             "transition_diverged", "tank_volume", "rotor_clearance", "non_finite"]
STATUS_NAMES = ["success", "criteria_failed", "sizing_max_iterations", "sizing_diverged",
                "mission_infeasible", "input_out_of_range", "sizing_no_closure",
                "model_not_finite"]
B_HYDROGEN, B_POWER, B_BATTERY, B_TW, B_STALL, B_WIND, B_SIZING, B_INPUT = (1 << k for k in range(8))
B_ROTOR_CLEARANCE, B_NON_FINITE = 1 << 15, 1 << 16
S_SUCCESS, S_CRITERIA, S_INFEASIBLE, S_OUT_OF_RANGE, S_NO_CLOSURE, S_NOT_FINITE = 0, 1, 4, 5, 6, 7


# ---------------------------------------------------------------------------------------------
# The fixed (not sampled) values both studies reach: the TOML's where it gives them, else the
# in-class defaults of the parameter structs (models/include/h2vtol/models/*.hpp; `h2vtol fields`
# prints them).
def fixed_config(study):
    c = dict(
        # [avionics], [battery] (BatteryParams: max_power_W 1500, specific_power 0,
        # depth_of_discharge 1, initial_state_of_charge 1, recharge_power_W 0)
        avionics_kg=0.3, avionics_power_W=20.0,
        battery_kg=0.5, battery_specific_energy_Wh_kg=150.0, battery_max_power_W=1500.0,
        battery_dod=1.0, battery_soc0=1.0,
        # [fuel_cell]: constant model, sizing given, parasitic 0, degradation 1, no BoP mass
        fc_rated_W=2000.0, fc_mass_kg=1.5, fc_parasitic=0.0, fc_degradation=1.0,
        # [rotor]: seed_vtol layout, in_airframe masses
        rotor_count=5, propulsive_efficiency=0.75, max_thrust_N=36.0,
        # [wing]: fixed wing, required C_L, K given, C_L,max 1.4, no download
        span_m=2.0, induced_drag_factor=0.05, max_lift_coefficient=1.4,
        # [storage]: usable_fraction 1, max_volume_L 0 (no tank-volume criterion)
        usable_fraction=1.0,
        # [mission]: loiter 0 s in hover, climb/transition 0 s, landing transition 0 s
        takeoff_hover_s=300.0, climb_transition_s=0.0, loiter_s=0.0, transition_landing_s=0.0,
        cruise_out_m=25000.0, cruise_return_m=25000.0, reserve_fraction=0.4,
        # [requirements]
        min_thrust_to_weight=1.5, landing_reserve_fraction=0.1,
        # [flight] hub positions of the seed layout (rotor clearance)
        front_rotor_x_m=0.6, rear_rotor_x_m=-0.6, wing_rotor_y_m=0.8,
        # [sizing]
        max_iterations=50, relaxation=1.0, max_takeoff_mass_kg=1000.0, tolerance_kg=0.01,
    )
    if study == "baseline":
        c.update(initial_hydrogen_kg=0.5, wind_speed_m_s=None)
    else:
        c.update(initial_hydrogen_kg=0.02, wind_speed_m_s=0.0)
    return c


# The baseline's sampled fields and their nominal values (the design is sized at these).
BASELINE_NOMINAL = {
    "airframe.mass_kg": 5.0, "payload.mass_kg": 2.0, "fuel_cell.efficiency": 0.55,
    "storage.gravimetric_density": 0.04, "rotor.figure_of_merit": 0.75,
    "rotor.motor_efficiency": 0.85, "wing.zero_lift_drag_coefficient": 0.025,
    "wind.speed_m_s": 0.0,
}
BASELINE_FIXED = {"rotor.radius_m": 0.25, "wing.area_m2": 0.8, "mission.cruise_speed_m_s": 20.0}

# FieldRange of each sampled field (min, min_open, max, max_open): StudySampler::apply marks a
# sample whose value is outside as input_out_of_range.
FIELD_RANGES = {
    "airframe.mass_kg": (0.0, True, 10000.0, False),
    "payload.mass_kg": (0.0, False, 10000.0, False),
    "fuel_cell.efficiency": (0.01, False, 1.0, False),
    "storage.gravimetric_density": (1e-4, False, 1.0, True),
    "rotor.figure_of_merit": (0.01, False, 1.0, False),
    "rotor.motor_efficiency": (0.01, False, 1.0, False),
    "wing.zero_lift_drag_coefficient": (0.0, True, 1.0, False),
    "wind.speed_m_s": (0.0, False, 100.0, False),
    "rotor.radius_m": (0.005, False, 10.0, False),
    "wing.area_m2": (0.01, False, 1000.0, False),
    "mission.cruise_speed_m_s": (1.0, False, 200.0, False),
}


def in_range(name, x):
    lo, lo_open, hi, hi_open = FIELD_RANGES[name]
    ok = np.isfinite(x)
    ok &= (x > lo) if lo_open else (x >= lo)
    ok &= (x < hi) if hi_open else (x <= hi)
    return ok


# ---------------------------------------------------------------------------------------------
# Distributions: numpy's own.
def truncated_normal(rng, n, mean, std, lo, hi):
    """Exact truncated normal by rejection from numpy's normal (acceptance >= 99 % here)."""
    out = rng.normal(mean, std, n)
    bad = np.flatnonzero((out < lo) | (out > hi))
    while bad.size:
        redraw = rng.normal(mean, std, bad.size)
        out[bad] = redraw
        bad = bad[(redraw < lo) | (redraw > hi)]
    return out


def draw_baseline(rng, n):
    return {
        "airframe.mass_kg": rng.normal(5.15, 0.15, n),
        "payload.mass_kg": rng.triangular(1.8, 2.0, 2.4, n),
        "fuel_cell.efficiency": truncated_normal(rng, n, 0.55, 0.02, 0.48, 0.60),
        "storage.gravimetric_density": rng.triangular(0.036, 0.04, 0.043, n),
        "rotor.figure_of_merit": truncated_normal(rng, n, 0.74, 0.02, 0.66, 0.80),
        "rotor.motor_efficiency": truncated_normal(rng, n, 0.85, 0.015, 0.80, 0.90),
        "wing.zero_lift_drag_coefficient": rng.lognormal(-3.6888794541139363, 0.08, n),
        "wind.speed_m_s": 4.0 * rng.weibull(2.0, n),
    }


def draw_design_space(rng, n):
    return {
        "airframe.mass_kg": rng.uniform(4.5, 6.0, n),
        "payload.mass_kg": rng.choice(np.array([1.0, 2.0, 3.0]), n, p=[0.25, 0.5, 0.25]),
        "fuel_cell.efficiency": rng.uniform(0.50, 0.60, n),
        "storage.gravimetric_density": rng.uniform(0.03, 0.06, n),
        "rotor.radius_m": rng.uniform(0.20, 0.32, n),
        "rotor.figure_of_merit": rng.triangular(0.65, 0.75, 0.80, n),
        "rotor.motor_efficiency": rng.uniform(0.80, 0.90, n),
        "wing.area_m2": rng.uniform(0.6, 1.2, n),
        "wing.zero_lift_drag_coefficient": rng.uniform(0.020, 0.035, n),
        "mission.cruise_speed_m_s": rng.uniform(15.0, 28.0, n),
    }


# ---------------------------------------------------------------------------------------------
# Models, vectorised. `x` holds the per-sample values (arrays or scalars), `c` the fixed ones.
def fixed_mass_kg(x, c):
    # sizing.cpp fixed_mass_kg: airframe + stack + battery + avionics + payload + components
    # (component_breakdown: in_airframe motors/ESCs/propellers/wing, no balance of plant: 0).
    return (((((x["airframe.mass_kg"] + c["fc_mass_kg"]) + c["battery_kg"]) + c["avionics_kg"])
             + x["payload.mass_kg"]) + 0.0)


def hover_power_W(x, c, mass):
    # mission.cpp hover_power_W -> rotor.cpp vertical_flight_power at climb 0 (no download).
    n = c["rotor_count"]
    thrust = mass * G
    r = x["rotor.radius_m"]
    area = PI * r * r
    per_rotor = thrust / n
    v_ind = np.sqrt(per_rotor * 1.0 / (2.0 * RHO * area))      # eq. (7)-(8), cos(0) = 1
    ideal = n * per_rotor * v_ind                                # eq. (38)
    climb = thrust * 0.0
    shaft = (ideal + climb) / x["rotor.figure_of_merit"]         # eq. (10)
    return shaft / x["rotor.motor_efficiency"] + c["avionics_power_W"]   # eq. (11) + P_av


def cruise(x, c, mass):
    # wing.cpp wing_level_flight (required C_L) and mission.cpp level_flight_power_W.
    weight = mass * G
    v = x["mission.cruise_speed_m_s"]
    q_s = 0.5 * RHO * v * v * x["wing.area_m2"]
    cl_req = weight / q_s                                          # eq. (41)-(42)
    cl = cl_req                                                    # lift_coefficient_mode = required
    k = c["induced_drag_factor"]
    cd = x["wing.zero_lift_drag_coefficient"] + k * cl * cl        # eq. (16)-(17)
    drag = q_s * cd
    power = drag * v / c["propulsive_efficiency"] + c["avionics_power_W"]   # eq. (40)-(43)
    return power, cl, cl_req


def fly_mission(x, c, mass, head_out, head_ret):
    """mission.cpp fly_mission = account_mission(mission_powers(...)). Returns a dict; `ok`
    False where a leg's ground speed is not positive (then the rest is meaningless)."""
    v = x["mission.cruise_speed_m_s"]
    gs_out = v - head_out
    gs_ret = v - head_ret
    ok = np.ones(np.shape(mass), dtype=bool)
    if c["cruise_out_m"] > 0.0:
        ok &= gs_out > 0.0
    if c["cruise_return_m"] > 0.0:
        ok &= gs_ret > 0.0
    p_hover = hover_power_W(x, c, mass)
    p_trans = p_hover           # transition_power_W 0, climb_rate 0: hover power
    p_cruise, cl, cl_req = cruise(x, c, mass)
    p_loiter = p_hover          # loiter_mode = hover
    net = c["fc_rated_W"] * (1.0 - c["fc_parasitic"])              # net_rated_power_W
    eta = x["fuel_cell.efficiency"] * c["fc_degradation"]         # eq. (53)

    def flow(power):
        # supply_operating_point: gross of min(P, net); eq. (55)
        gross = np.minimum(power, net) / (1.0 - c["fc_parasitic"])
        return gross / (eta * LHV_J_KG)

    with np.errstate(divide="ignore", invalid="ignore"):
        t_out = np.where(gs_out > 0.0, c["cruise_out_m"] / gs_out, 0.0) if c["cruise_out_m"] > 0.0 else 0.0
        t_ret = np.where(gs_ret > 0.0, c["cruise_return_m"] / gs_ret, 0.0) if c["cruise_return_m"] > 0.0 else 0.0
    f_hover, f_cruise = flow(p_hover), flow(p_cruise)
    f_trans, f_loiter = f_hover, f_hover
    # The six segments (seed 9.1) in order: duration, power, flow.
    segments = [(c["takeoff_hover_s"], p_hover, f_hover),
                (c["climb_transition_s"], p_trans, f_trans),
                (t_out, p_cruise, f_cruise),
                (c["loiter_s"], p_loiter, f_loiter),
                (t_ret, p_cruise, f_cruise),
                (c["transition_landing_s"], p_hover, f_hover)]
    energy = hydrogen = battery = duration = 0.0
    depletion = max_depletion = 0.0
    peak = 0.0
    for dur, power, fl in segments:
        fc_power = np.minimum(power, net)
        batt_power = power - fc_power
        energy = energy + power * dur                     # eq. (60)
        hydrogen = hydrogen + fl * dur                    # eq. (55)-(56)
        depletion = depletion + batt_power * dur          # recharge_power_W = 0: none put back
        max_depletion = np.maximum(max_depletion, depletion)
        battery = battery + batt_power * dur
        duration = duration + dur
        peak = np.where(np.asarray(dur) > 0.0, np.maximum(peak, power), peak)
    return dict(ok=ok, hover_power_W=p_hover, cruise_power_W=p_cruise, cl=cl, cl_req=cl_req,
                energy_J=energy, hydrogen_kg=hydrogen, battery_energy_J=battery,
                max_battery_depletion_J=max_depletion, duration_s=duration, peak_power_W=peak,
                hydrogen_with_reserve_kg=(1.0 + c["reserve_fraction"]) * hydrogen)  # eq. (58)


def judge(x, c, mass, h_loaded, tank_kg, m, head_out, head_ret):
    """sample.cpp judge + criteria.cpp evaluate_criteria + guard_finite. Returns (status,
    failures, outputs dict)."""
    shape = np.shape(mass)
    weight = mass * G
    used = m["hydrogen_kg"]
    usable = h_loaded * c["usable_fraction"]
    margin = usable - used * (1.0 + c["landing_reserve_fraction"])
    t_w = c["rotor_count"] * c["max_thrust_N"] / weight                     # eq. (82)
    fail = np.zeros(shape, dtype=np.uint32)
    # ground speed
    v = x["mission.cruise_speed_m_s"]
    ground = np.full(shape, np.inf)
    if c["cruise_out_m"] > 0.0:
        ground = np.minimum(ground, (v - head_out) / v)
    if c["cruise_return_m"] > 0.0:
        ground = np.minimum(ground, (v - head_ret) / v)
    ground = np.where(ground == 0.0, -MARGINLESS, ground)
    fail |= np.where(ground >= 0.0, 0, B_WIND).astype(np.uint32)
    tw_min = c["min_thrust_to_weight"]
    if tw_min > 0.0:
        fail |= np.where((t_w - tw_min) / tw_min >= 0.0, 0, B_TW).astype(np.uint32)
    # rotor clearance (seed_vtol): min(2 y_w, |x_r|, hypot(x_f, y_w), hypot(x_f - x_r, y_w))
    xf, xr, yw = c["front_rotor_x_m"], c["rear_rotor_x_m"], c["wing_rotor_y_m"]
    spacing = min(2.0 * yw, abs(xr), math.hypot(xf, yw), math.hypot(xf - xr, yw))
    diameter = 2.0 * x["rotor.radius_m"]
    fail |= np.where((spacing - diameter) / diameter >= 0.0, 0, B_ROTOR_CLEARANCE).astype(np.uint32)
    # storage.max_volume_L = 0: no tank-volume criterion
    flown = m["ok"]
    with np.errstate(divide="ignore", invalid="ignore"):
        h_margin = np.where(usable > 0.0, margin / usable, np.where(margin < 0.0, -1.0, 0.0))
        available = c["fc_rated_W"] * (1.0 - c["fc_parasitic"]) + c["battery_max_power_W"]
        p_margin = (available - m["peak_power_W"]) / available
        capacity_Wh = c["battery_kg"] * c["battery_specific_energy_Wh_kg"]
        usable_Wh = capacity_Wh * (c["battery_soc0"] - (1.0 - c["battery_dod"]))
        used_Wh = m["max_battery_depletion_J"] / J_PER_WH
        if usable_Wh > 0.0:
            b_margin = (usable_Wh - used_Wh) / usable_Wh
        else:
            b_margin = np.where(used_Wh > 0.0, -1.0, np.inf)
        cl_max = c["max_lift_coefficient"]
        s_margin = (cl_max - np.maximum(m["cl"], m["cl_req"])) / cl_max
    # loiter_mode = hover: no loiter stall; constant fuel cell: always within its curve
    for mg, bit in ((h_margin, B_HYDROGEN), (p_margin, B_POWER), (b_margin, B_BATTERY),
                    (s_margin, B_STALL)):
        fail |= np.where(flown & ~(mg >= 0.0), bit, 0).astype(np.uint32)
    out = {
        "takeoff_mass_kg": mass, "hydrogen_loaded_kg": h_loaded, "tank_mass_kg": tank_kg,
        "thrust_to_weight": t_w,
        "hydrogen_used_kg": used, "hydrogen_margin_kg": margin,
        "mission_energy_Wh": m["energy_J"] / J_PER_WH,
        "hover_power_W": m["hover_power_W"], "cruise_power_W": m["cruise_power_W"],
        "peak_power_W": m["peak_power_W"],
        "battery_energy_used_Wh": m["battery_energy_J"] / J_PER_WH,
        "mission_time_min": m["duration_s"] / 60.0,
    }
    out = {k: np.broadcast_to(np.asarray(v, dtype=float), shape).copy() for k, v in out.items()}
    for k in ("hydrogen_used_kg", "hydrogen_margin_kg", "mission_energy_Wh", "hover_power_W",
              "cruise_power_W", "peak_power_W", "battery_energy_used_Wh", "mission_time_min"):
        out[k][~flown] = 0.0                  # not set when the mission is not flown
    status = np.where(flown, np.where(fail != 0, S_CRITERIA, S_SUCCESS), S_INFEASIBLE).astype(np.uint8)
    return status, fail, out


def guard_finite(status, fail, out):
    finite = np.ones(status.shape, dtype=bool)
    for k in OUTPUTS:
        bad = ~np.isfinite(out[k])
        out[k][bad] = 0.0
        finite &= ~bad
    status[~finite] = S_NOT_FINITE
    fail[~finite] |= np.uint32(B_NON_FINITE)


def mark_out_of_range(x, status, fail, out):
    ok = np.ones(status.shape, dtype=bool)
    for name, v in x.items():
        if name in FIELD_RANGES and np.ndim(v) > 0:
            ok &= in_range(name, v)
    bad = ~ok
    if bad.any():                          # out_of_range_sample(): outputs 0, bit input
        status[bad] = S_OUT_OF_RANGE
        fail[bad] = B_INPUT
        for k in OUTPUTS:
            out[k][bad] = 0.0


def winds(x, c):
    # wind.mode = head_out_tail_back: headwind out, tailwind back.
    w = x["wind.speed_m_s"] if "wind.speed_m_s" in x else c["wind_speed_m_s"]
    return w, -w


# ---------------------------------------------------------------------------------------------
# Sizing (sizing.cpp size_aircraft without component models: sizes_components false).
def sizing_map(x, c, m_total):
    """One pass of eq. (64)-(66): (ok, next)."""
    head_out, head_ret = winds(x, c)
    fl = fly_mission(x, c, m_total, head_out, head_ret)
    h_loaded = fl["hydrogen_with_reserve_kg"] / c["usable_fraction"]
    nxt = fixed_mass_kg(x, c) + h_loaded / x["storage.gravimetric_density"]   # eq. (66)
    return fl["ok"], nxt


def _take(x, idx):
    return {k: (v[idx] if np.ndim(v) > 0 else v) for k, v in x.items()}


def _scalar(x, i):
    return {k: (np.asarray(v[i:i + 1]) if np.ndim(v) > 0 else v) for k, v in x.items()}


def _bracketed(x1, c, fixed0, m0):
    """sizing.cpp's fallback for a lane that does not converge: the lightest root of F(m) - m on
    a 64-point geometric grid, refined by illinois_root. Scalar (one lane)."""
    def residual(mv):
        ok, nxt = sizing_map(x1, c, np.array([mv]))
        return (float(nxt[0]) if ok[0] else 0.0) - mv

    lo = max(fixed0, 1e-6)
    hi = c["max_takeoff_mass_kg"]
    a = lo
    r_a = residual(a)
    for k in range(1, 65):
        if not hi > lo:
            break
        b = lo * math.pow(hi / lo, k / 64)
        r_b = residual(b)
        if r_a >= 0.0 and r_b <= 0.0:
            return True, _illinois(residual, a, b, 0.1 * c["tolerance_kg"])
        a, r_a = b, r_b
    return False, m0


def _illinois(f, lo, hi, tol):
    f_lo, f_hi = f(lo), f(hi)
    if f_lo == 0.0:
        return lo
    if f_hi == 0.0:
        return hi
    side = 0
    for _ in range(200):
        if not hi - lo > tol:
            break
        xm = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        if not (lo < xm < hi):
            xm = 0.5 * (lo + hi)
        fx = f(xm)
        if fx == 0.0:
            return xm
        if (fx > 0.0) == (f_lo > 0.0):
            lo, f_lo = xm, fx
            if side == -1:
                f_hi *= 0.5
            side = -1
        else:
            hi, f_hi = xm, fx
            if side == 1:
                f_lo *= 0.5
            side = 1
    return 0.5 * (lo + hi)


def size_aircraft(x, c, n):
    """Vectorised fixed point of models/numerics fixed_point.hpp over the n lanes, converged
    lanes masked out. Returns (status 'converged'|'no_closure'|'infeasible' as codes, m_design,
    iterations, counts of the closures)."""
    fixed0 = np.broadcast_to(fixed_mass_kg(x, c), (n,)).astype(float)
    gd = x["storage.gravimetric_density"]
    m0 = fixed0 + c["initial_hydrogen_kg"] / gd
    m0 = np.broadcast_to(m0, (n,)).astype(float).copy()
    xcur = m0.copy()
    last = m0.copy()                       # history.x[iterations]
    prev_step = np.zeros(n)
    same = np.zeros(n, dtype=np.int32)
    alt = np.zeros(n, dtype=np.int32)
    iters = np.zeros(n, dtype=np.int32)
    # 0 running, 1 converged, 2 diverged, 3 map_failed, 4 max_iterations
    fp = np.zeros(n, dtype=np.int8)
    active = np.arange(n)
    cap = min(c["max_iterations"], 200)
    lam = c["relaxation"]
    for k in range(1, cap + 1):
        if active.size == 0:
            break
        xa = _take(x, active)
        xk = xcur[active]
        ok, fx = sizing_map(xa, c, xk)
        failed = ~ok
        nxt = lam * fx + (1.0 - lam) * xk
        nonfinite = ok & ~np.isfinite(nxt)
        stored = ok & np.isfinite(nxt)
        last[active[stored]] = nxt[stored]
        iters[active[stored]] = k
        out_of = stored & ((nxt < 0.0) | (nxt > c["max_takeoff_mass_kg"]))
        step = nxt - xk
        conv = stored & ~out_of & (np.abs(step) < c["tolerance_kg"])
        cont = stored & ~out_of & ~conv
        ps = prev_step[active]
        grow = (k > 1) & (np.abs(step) > np.abs(ps))
        same_way = grow & ((step > 0.0) == (ps > 0.0))
        s_new = np.where(grow & same_way, same[active] + 1, 0)
        a_new = np.where(grow & ~same_way, alt[active] + 1, 0)
        div_growth = cont & ((s_new >= 3) | (a_new >= 4))
        fp[active[failed]] = 3
        fp[active[nonfinite | out_of | div_growth]] = 2
        fp[active[conv]] = 1
        keep = cont & ~div_growth
        idx = active[keep]
        same[idx] = s_new[keep]
        alt[idx] = a_new[keep]
        prev_step[idx] = step[keep]
        xcur[idx] = nxt[keep]
        active = idx
    fp[active] = 4
    m_design = last.copy()
    status = np.where(fp == 1, 0, np.where(fp == 3, 2, 1)).astype(np.int8)  # 0 conv 1 no_closure 2 infeasible
    bracketed = 0
    for i in np.flatnonzero((fp == 2) | (fp == 4)):
        found, md = _bracketed(_scalar(x, i), c, float(fixed0[i]), float(m0[i]))
        m_design[i] = md
        status[i] = 0 if found else 1
        bracketed += int(found)
    m_design = np.where((m_design >= 0.0) & (m_design <= c["max_takeoff_mass_kg"]), m_design, m0)
    counts = dict(fixed_point=int(np.count_nonzero(fp == 1)), bracketed=bracketed,
                  no_closure=int(np.count_nonzero(status == 1)),
                  infeasible=int(np.count_nonzero(status == 2)))
    return status, m_design, iters, counts


def sized_design(x, c, n):
    """size_aircraft's result at the closure: (status, total mass, hydrogen, tank, mission)."""
    status, m_design, iters, counts = size_aircraft(x, c, n)
    head_out, head_ret = winds(x, c)
    mission = fly_mission(x, c, m_design, head_out, head_ret)
    fixed = fixed_mass_kg(x, c)
    gd = x["storage.gravimetric_density"]
    hydrogen = np.maximum(0.0, (m_design - fixed) * gd)          # hydrogen_for_system_mass_kg
    tank = hydrogen / gd                                          # eq. (59)
    # mass_breakdown's eq. (66) order: airframe + fc + tank + battery + avionics + payload + comp.
    total = ((((((x["airframe.mass_kg"] + c["fc_mass_kg"]) + tank) + c["battery_kg"])
               + c["avionics_kg"]) + x["payload.mass_kg"]) + 0.0)
    return status, total, hydrogen, tank, mission, m_design, iters, counts


# ---------------------------------------------------------------------------------------------
# The two studies, one block of samples each.
_NOMINAL_CACHE = {}


def baseline_nominal(c, h2vtol=None):
    """The nominal design (sized once at the nominal values): its loaded hydrogen. Computed by
    the port's sizing loop; with `h2vtol`, `h2vtol size studies/baseline.toml --json` is read
    too and must agree."""
    if "baseline" not in _NOMINAL_CACHE:
        x = {k: np.array([v]) for k, v in BASELINE_NOMINAL.items()}
        x.update(BASELINE_FIXED)
        status, total, hydrogen, tank, mission, m_design, iters, _ = sized_design(x, c, 1)
        assert status[0] == 0, "nominal design does not size"
        _NOMINAL_CACHE["baseline"] = dict(hydrogen_loaded_kg=float(hydrogen[0]),
                                          takeoff_mass_kg=float(total[0]),
                                          iterations=int(iters[0]), source="numpy")
    d = _NOMINAL_CACHE["baseline"]
    if h2vtol and "h2vtol_hydrogen_loaded_kg" not in d:
        j = json.loads(subprocess.run([h2vtol, "size", study_path("baseline"), "--json"],
                                      check=True, capture_output=True, text=True).stdout)
        d["h2vtol_hydrogen_loaded_kg"] = j["hydrogen_mass_kg"]
        d["h2vtol_takeoff_mass_kg"] = j["takeoff_mass_kg"]
        d["h2vtol_iterations"] = j["iterations"]
        rel = abs(j["hydrogen_mass_kg"] - d["hydrogen_loaded_kg"]) / j["hydrogen_mass_kg"]
        d["relative_difference"] = rel
        # `size --json` prints 10 significant digits; the results file's constant column
        # hydrogen_loaded_kg carries the full value (compared to 1e-12 by --check).
        if rel > 1e-9 or j["iterations"] != d["iterations"]:
            raise SystemExit(f"nominal design differs: numpy {d['hydrogen_loaded_kg']!r} kg in "
                             f"{d['iterations']} iterations, h2vtol {j['hydrogen_mass_kg']!r} kg "
                             f"in {j['iterations']}")
    return _NOMINAL_CACHE["baseline"]


def evaluate_baseline(x, c, nominal):
    """sample.cpp fly_design for each sample: the nominal design as built with the sample's
    values (no component sizing: with_sized_components changes nothing; mass offset 0)."""
    x = dict(x)
    x.update(BASELINE_FIXED)
    n = x["airframe.mass_kg"].shape[0]
    h = nominal["hydrogen_loaded_kg"]
    tank = h / x["storage.gravimetric_density"]                       # eq. (59), as built
    mass = fixed_mass_kg(x, c) + tank + 0.0                            # flight_mass_kg, offset 0
    head_out, head_ret = winds(x, c)
    m = fly_mission(x, c, mass, head_out, head_ret)
    status, fail, out = judge(x, c, mass, np.full(n, h), tank, m, head_out, head_ret)
    guard_finite(status, fail, out)
    mark_out_of_range(x, status, fail, out)
    return status, fail, out


def evaluate_design_space(x, c):
    """sample.cpp size_design for each sample."""
    n = x["airframe.mass_kg"].shape[0]
    sstat, total, hydrogen, tank, mission, _, iters, counts = sized_design(x, c, n)
    head_out, head_ret = winds(x, c)
    status, fail, out = judge(x, c, total, hydrogen, tank, mission, head_out, head_ret)
    nc = sstat == 1
    fail[nc] |= np.uint32(B_SIZING)
    status[nc] = S_NO_CLOSURE
    status[sstat == 2] = S_INFEASIBLE
    guard_finite(status, fail, out)
    mark_out_of_range(x, status, fail, out)
    return status, fail, out, counts


# ---------------------------------------------------------------------------------------------
class Accumulator:
    """P(success), status and failure-bit counts, and each output's mean and standard deviation
    over the samples that flew (status 0 or 1), as /summary does; shifted sums keep a constant
    column's mean exact."""

    def __init__(self):
        self.n = 0
        self.status = np.zeros(8, dtype=np.int64)
        self.bits = np.zeros(17, dtype=np.int64)
        self.flown = 0
        self.ref = None
        self.s1 = {k: 0.0 for k in OUTPUTS}
        self.s2 = {k: 0.0 for k in OUTPUTS}
        self.lo = {k: math.inf for k in OUTPUTS}
        self.hi = {k: -math.inf for k in OUTPUTS}

    def add(self, status, fail, out):
        self.n += status.size
        self.status += np.bincount(status, minlength=8)[:8]
        for b in range(17):
            self.bits[b] += int(np.count_nonzero(fail & np.uint32(1 << b)))
        flown = status <= 1
        nf = int(np.count_nonzero(flown))
        if nf == 0:
            return
        if self.ref is None:
            self.ref = {k: float(out[k][flown][0]) for k in OUTPUTS}
        self.flown += nf
        for k in OUTPUTS:
            d = out[k][flown] - self.ref[k]
            self.s1[k] += float(d.sum())
            self.s2[k] += float(np.dot(d, d))
            self.lo[k] = min(self.lo[k], float(out[k][flown].min()))
            self.hi[k] = max(self.hi[k], float(out[k][flown].max()))

    def summary(self):
        res = dict(samples=self.n, p_success=self.status[0] / self.n,
                   status_counts={STATUS_NAMES[i]: int(v) for i, v in enumerate(self.status)},
                   failure_mode_counts={BIT_NAMES[i]: int(v) for i, v in enumerate(self.bits)},
                   flown=self.flown, outputs={})
        for k in OUTPUTS:
            if self.flown == 0:
                continue
            m = self.s1[k] / self.flown
            var = max(self.s2[k] / self.flown - m * m, 0.0) * self.flown / max(self.flown - 1, 1)
            res["outputs"][k] = dict(mean=self.ref[k] + m, std=math.sqrt(var), min=self.lo[k],
                                     max=self.hi[k], constant=self.lo[k] == self.hi[k])
        return res


def study_path(study):
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "studies", study + ".toml"))


def run_port(study, samples, seed, block=65536, h2vtol=None):
    """Runs the port; returns its summary with the seconds of the blocks (draws, evaluation and
    reduction, each also on its own)."""
    c = fixed_config(study)
    rng = np.random.default_rng(seed)
    acc = Accumulator()
    nominal = baseline_nominal(c, h2vtol) if study == "baseline" else None
    closures = dict(fixed_point=0, bracketed=0, no_closure=0, infeasible=0)
    seconds = draw_s = reduce_s = 0.0
    done = 0
    while done < samples:
        n = min(block, samples - done)
        t0 = time.perf_counter()
        x = draw_baseline(rng, n) if study == "baseline" else draw_design_space(rng, n)
        t1 = time.perf_counter()
        if study == "baseline":
            status, fail, out = evaluate_baseline(x, c, nominal)
        else:
            status, fail, out, counts = evaluate_design_space(x, c)
            for k in closures:
                closures[k] += counts[k]
        t2 = time.perf_counter()
        acc.add(status, fail, out)
        t3 = time.perf_counter()
        seconds += t3 - t0
        draw_s += t1 - t0
        reduce_s += t3 - t2
        done += n
    res = acc.summary()
    res.update(study=study, seed=seed, block=block, seconds=seconds, draw_seconds=draw_s,
               evaluate_seconds=seconds - draw_s - reduce_s, reduce_seconds=reduce_s,
               samples_per_s=samples / seconds if seconds > 0 else 0.0)
    if nominal:
        res["nominal"] = nominal
    if study == "design_space":
        res["closures"] = closures
    return res


# ---------------------------------------------------------------------------------------------
def read_h5(path):
    """P(success), counts and every output's mean/std over the flown samples of an h2vtol file."""
    import h5py
    with h5py.File(path, "r") as f:
        status = f["status"][:]
        fail = f["failure_modes"][:]
        flown = status <= 1
        res = dict(samples=int(status.size), p_success=float(np.mean(status == 0)),
                   summary_p_success=float(f["summary/p_success"][()]),
                   sampler=f.attrs["sampler"].decode() if isinstance(f.attrs["sampler"], bytes) else str(f.attrs["sampler"]),
                   failure_mode_counts={BIT_NAMES[b]: int(np.count_nonzero(fail & (1 << b))) for b in range(17)},
                   status_counts={STATUS_NAMES[i]: int(v) for i, v in enumerate(np.bincount(status, minlength=8)[:8])},
                   flown=int(np.count_nonzero(flown)), outputs={})
        for k in OUTPUTS:
            col = f["outputs"][k][:][flown]
            ref = col[0]
            d = col - ref
            res["outputs"][k] = dict(mean=float(ref + d.mean()), std=float(col.std(ddof=1)),
                                     constant=bool(col.min() == col.max()),
                                     summary_mean=float(f[f"summary/outputs/{k}/mean"][()]))
    return res


def replay(path, study, block=65536):
    """The port evaluated on the h2vtol file's own sampled inputs (/inputs/*): per sample, the
    status and failure bits must be equal and each output equal to rounding. Returns a dict:
    samples, status_mismatches, failure_mismatches, max_rel_diff per output (relative to
    max(|h2vtol|, 1e-300); absolute where h2vtol stores 0)."""
    import h5py
    c = fixed_config(study)
    nominal = baseline_nominal(c) if study == "baseline" else None
    res = dict(samples=0, status_mismatches=0, failure_mismatches=0,
               max_rel_diff={k: 0.0 for k in OUTPUTS})
    with h5py.File(path, "r") as f:
        names = list(f["inputs"])
        n = f["status"].shape[0]
        for first in range(0, n, block):
            last = min(n, first + block)
            x = {k: f["inputs"][k][first:last] for k in names}
            if study == "baseline":
                status, fail, out = evaluate_baseline(x, c, nominal)
            else:
                status, fail, out, _ = evaluate_design_space(x, c)
            res["samples"] += last - first
            res["status_mismatches"] += int(np.count_nonzero(status != f["status"][first:last]))
            res["failure_mismatches"] += int(np.count_nonzero(fail != f["failure_modes"][first:last]))
            for k in OUTPUTS:
                ref = f["outputs"][k][first:last]
                d = np.abs(out[k] - ref) / np.maximum(np.abs(ref), 1e-300)
                d = np.where(ref == 0.0, np.abs(out[k]), d)
                res["max_rel_diff"][k] = max(res["max_rel_diff"][k], float(d.max()))
    return res


def compare(port, ref, tol_z=4.5, const_rel=1e-12):
    """z-scores of the port against an h2vtol file: P(success), each failure mode's share and
    each output's mean (combined standard errors). Returns (rows, all_ok)."""
    rows = []
    ok = True
    n1, n2 = port["samples"], ref["samples"]

    def zp(p1, p2):
        se = math.sqrt(p1 * (1 - p1) / n1 + p2 * (1 - p2) / n2)
        return (p1 - p2) / se if se > 0 else (0.0 if p1 == p2 else math.inf)

    z = zp(port["p_success"], ref["p_success"])
    rows.append(("p_success", port["p_success"], ref["p_success"], z, abs(z) <= tol_z))
    for name in BIT_NAMES:
        p1 = port["failure_mode_counts"][name] / n1
        p2 = ref["failure_mode_counts"][name] / n2
        if p1 == 0 and p2 == 0:
            continue
        z = zp(p1, p2)
        rows.append((f"share {name}", p1, p2, z, abs(z) <= tol_z))
    for k in OUTPUTS:
        a, b = port["outputs"][k], ref["outputs"][k]
        se = math.sqrt(a["std"] ** 2 / port["flown"] + b["std"] ** 2 / ref["flown"])
        if a["constant"] and b["constant"]:
            rel = abs(a["mean"] - b["mean"]) / max(abs(b["mean"]), 1e-300)
            rows.append((f"mean {k} (constant, rel. diff.)", a["mean"], b["mean"], rel, rel <= const_rel))
        else:
            z = (a["mean"] - b["mean"]) / se
            rows.append((f"mean {k}", a["mean"], b["mean"], z, abs(z) <= tol_z))
    for r in rows:
        ok = ok and r[4]
    return rows, ok


def print_rows(rows):
    print(f"{'quantity':<48} {'numpy port':>16} {'h2vtol':>16} {'z':>9}")
    for name, a, b, z, good in rows:
        print(f"{name:<48} {a:16.9g} {b:16.9g} {z:9.3g}{'' if good else '  <-- FAIL'}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--study", choices=["baseline", "design_space"], default="baseline")
    ap.add_argument("--samples", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=20261214)
    ap.add_argument("--block", type=int, default=65536,
                    help="samples per vectorised block (default 65536: 2x faster than 10^6 here, "
                         "the arrays stay in cache; memory is bounded by the block either way)")
    ap.add_argument("--h2vtol", help="h2vtol binary: cross-check the nominal design with `size --json`")
    ap.add_argument("--check", metavar="FILE.h5", help="compare with an h2vtol results file")
    ap.add_argument("--tol-z", type=float, default=4.5)
    ap.add_argument("--time", action="store_true", help="print seconds and samples/s")
    ap.add_argument("--json", metavar="FILE", help="write the port's summary (and the check) as JSON")
    args = ap.parse_args(argv)
    res = run_port(args.study, args.samples, args.seed, args.block, args.h2vtol)
    print(f"numpy port of studies/{args.study}.toml: {res['samples']} samples, seed {args.seed}")
    print(f"P(success) = {res['p_success']:.6f}")
    print("status counts: " + ", ".join(f"{k} {v}" for k, v in res["status_counts"].items() if v))
    print("failure modes: " + ", ".join(f"{k} {v}" for k, v in res["failure_mode_counts"].items() if v))
    if "nominal" in res:
        print(f"nominal design: hydrogen loaded {res['nominal']['hydrogen_loaded_kg']!r} kg"
              + (f" (h2vtol size: {res['nominal']['h2vtol_hydrogen_loaded_kg']!r})"
                 if "h2vtol_hydrogen_loaded_kg" in res["nominal"] else ""))
    if "closures" in res:
        print("closures: " + ", ".join(f"{k} {v}" for k, v in res["closures"].items()))
    for k, s in res["outputs"].items():
        print(f"  {k:<24} mean {s['mean']:.9g}  std {s['std']:.6g}  [{s['min']:.6g}, {s['max']:.6g}]")
    if args.time:
        print(f"time: {res['seconds']:.3f} s, {res['samples_per_s']:.4g} samples/s (blocks of "
              f"{args.block}: draws {res['draw_seconds']:.3f} s, evaluation "
              f"{res['evaluate_seconds']:.3f} s, reduction {res['reduce_seconds']:.3f} s)")
    ok = True
    if args.check:
        ref = read_h5(args.check)
        rows, ok = compare(res, ref, args.tol_z)
        print(f"\ncheck against {args.check} ({ref['samples']} samples, sampler {ref['sampler']}):")
        print_rows(rows)
        print("agreement: " + ("all within tolerance" if ok else "FAILED"))
        rp = replay(args.check, args.study, args.block)
        print(f"replay of the file's own inputs through the port: {rp['samples']} samples, "
              f"{rp['status_mismatches']} status and {rp['failure_mismatches']} failure-mode "
              f"mismatches; largest relative output difference "
              f"{max(rp['max_rel_diff'].values()):.3g}")
        res["check"] = dict(file=args.check, rows=[dict(quantity=r[0], port=r[1], h2vtol=r[2],
                                                         z=r[3], ok=bool(r[4])) for r in rows], ok=ok,
                            replay=rp)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(res, f, indent=1)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
