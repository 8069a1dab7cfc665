#!/usr/bin/env python3
"""Cross-check against FASTSim 3.1 (issue 12): writes docs/validation-fastsim.md.

FASTSim's `2022 Tesla Model 3 RWD thrml` vehicle and our vehicle built
from the same published parameters drive WLTC class 3b, UDDS and HWFET
at 23 degC. Both use our packaged 1 Hz traces (resources/drive_cycles/;
FASTSim's own UDDS and HWFET agree with them to 0.0005 m/s), and we step
at 1 s so both evaluate each second at the same mean speed. The report
compares battery-terminal kWh/100 km and splits each gap term by term.

    scripts/fastsim_crosscheck.py [--fastsim-python PY] [--vehron BIN]

Without --fastsim-python it makes a virtual environment under
target/fastsim-venv and installs fastsim==3.1.0 from PyPI. --vehron
defaults to target/release/vehron (build it with
`cargo build --release --bin vehron`). The script also (re)writes our
vehicle, resources/vehicles/fastsim_tesla_model3_rwd.yaml, and its motor
map from FASTSim's file, so the committed copies are its output too.

This is the one part of the repository that runs another program's
model; it is not part of the test command. It runs in two roles: the
report (standard library only) and, inside the FASTSim environment, the
FASTSim runner (`--fastsim-worker`), which prints JSON.
"""

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
FASTSIM_VERSION = "3.1.0"
FASTSIM_VEHICLE = "2022 Tesla Model 3 RWD thrml.yaml"
AMBIENT_C = 23.0
ZERO_C_K = 273.15
# (our cycle file, label): the traces both tools drive.
CYCLES = [("wltc_class3b.csv", "WLTC 3b"), ("udds.csv", "UDDS"), ("hwfet.csv", "HWFET")]
VEHICLE_NAME = "fastsim_tesla_model3_rwd"
VEHICLE_YAML = REPO / "resources" / "vehicles" / f"{VEHICLE_NAME}.yaml"
MOTOR_MAP = REPO / "resources" / "vehicles" / f"{VEHICLE_NAME}_motor_map.csv"
OUTPUT = REPO / "docs" / "validation-fastsim.md"
GOAL_PCT = 2.0

# Motor map grid: FASTSim's efficiency is a step function of output power
# over peak power, so the map only has to resolve power; a fine grid keeps
# the bilinear smoothing at each step's edge small.
MAP_MAX_RPM = 18000.0
MAP_SPEED_STEP_RPM = 150.0
MAP_TORQUE_STEP_NM = 5.0
PEAK_TORQUE_NM = 420.0
REDUCTION_RATIO = 9.0
# Not in FASTSim's file (its battery has a constant efficiency); they set
# only the battery's internal loss, not its terminal energy.
NOMINAL_VOLTAGE_V = 350.0
INTERNAL_RESISTANCE_OHM = 0.05


# ---------------------------------------------------------------- FASTSim side


def read_trace(path):
    """(time_s, speed_ms) of one of our cycle CSVs."""
    times, speeds = [], []
    for line in Path(path).read_text().splitlines():
        cells = line.split(",")
        if len(cells) < 2 or not cells[0].strip()[:1].isdigit():
            continue
        times.append(float(cells[0]))
        speeds.append(float(cells[1]) / 3.6)
    return times, speeds


def fastsim_vehicle_params(vd):
    """The published parameters our vehicle is built from."""
    bev = vd["pt_type"]["BEV"]
    em, res, ch = bev["em"], bev["res"], vd["chassis"]
    curve = em["eff_interp_achieved"]["data"]
    # Arrays come as {"v", "dim", "data"} from to_dict().
    flat = lambda a: a["data"] if isinstance(a, dict) else a  # noqa: E731
    hvac = vd["hvac"]["LumpedCabinAndRES"]
    return {
        "mass_kg": vd["mass_kilograms"],
        "cargo_kg": ch["cargo_mass_kilograms"],
        "drag_coefficient": ch["drag_coef"],
        "frontal_area_m2": ch["frontal_area_square_meters"],
        "crr": ch["wheel_rr_coef"],
        "wheel_inertia_kg_m2": ch["wheel_inertia_kilogram_square_meters"],
        "num_wheels": ch["num_wheels"],
        "wheel_radius_m": ch["wheel_radius_meters"],
        "transmission_efficiency": bev["transmission"]["eff_interp"],
        "em_peak_power_w": em["pwr_out_max_watts"],
        "em_power_fraction": flat(curve["grid"][0]),
        "em_efficiency": flat(curve["values"]),
        "em_interpolation": json.dumps(em["eff_interp_achieved"]["strategy"]),
        "battery_energy_j": res["energy_capacity_joules"],
        "battery_peak_power_w": res["pwr_out_max_watts"],
        "battery_efficiency": res["eff_interp"],
        "aux_w": vd["pwr_aux_base_watts"],
        "cabin_setpoint_k": hvac["te_set_cab_kelvin"],
        "cabin_deadband_k": hvac["te_deadband_cab_kelvin"],
    }


def step_energy(power_w, time_s):
    """Sum of P_i (t_i - t_(i-1)): FASTSim's powers hold over the step ending at i."""
    return [p * (time_s[i] - time_s[i - 1]) if i else 0.0 for i, p in enumerate(power_w)]


def drag_density(d):
    """The density FASTSim's drag power implies: its drag over ½ Cd A v̄³ per step
    (the density it records per step is not always the one its drag used)."""
    h, ch = d["veh"]["history"], d["veh"]["chassis"]
    v = h["speed_ach_meters_per_second"]
    densities = set()
    for i in range(1, len(v)):
        v_mean = 0.5 * (v[i] + v[i - 1])
        if v_mean > 1.0:
            rho = h["pwr_drag_watts"][i] / (0.5 * ch["drag_coef"] * ch["frontal_area_square_meters"] * v_mean**3)
            densities.add(round(rho, 10))
    return sorted(densities)


def fastsim_books(d):
    """FASTSim's run split into the terms our ledger keeps, joules."""
    h = d["veh"]["history"]
    bev = d["veh"]["pt_type"]["BEV"]
    em, res = bev["em"]["history"], bev["res"]["history"]
    t = h["time_seconds"]
    e = lambda key, src=h: step_energy(src[key], t)  # noqa: E731
    wheel = e("pwr_tractive_watts")
    elec = e("pwr_elec_prop_in_watts", em)
    kinetic = [a + w for a, w in zip(e("pwr_accel_watts"), e("pwr_whl_inertia_watts"))]
    hvac_aux = [a - d["veh"]["pwr_aux_base_watts"] * (t[i] - t[i - 1] if i else 0.0) for i, a in enumerate(e("pwr_aux_watts", res))]
    return {
        "distance_m": h["dist_meters"][-1],
        "duration_s": t[-1] - t[0],
        "trace_met": all(h["cyc_met"]),
        "air_density_kg_m3": drag_density(d),
        "aero_j": sum(e("pwr_drag_watts")),
        "rolling_j": sum(e("pwr_rr_watts")),
        "grade_j": sum(e("pwr_ascent_watts")),
        "inertia_accel_j": sum(k for k in kinetic if k > 0),
        "wheel_traction_j": sum(w for w in wheel if w > 0),
        "wheel_braking_j": -sum(w for w in wheel if w < 0),
        "drive_j": sum(x for x in elec if x > 0),
        "regen_j": -sum(x for x in elec if x < 0),
        "traction_loss_j": sum(x - w for x, w in zip(elec, wheel) if w > 0),
        "friction_brake_j": sum(e("pwr_brake_watts")),
        "aux_j": sum(e("pwr_aux_watts", res)) - sum(hvac_aux),
        "hvac_j": sum(hvac_aux),
        "terminal_j": sum(e("pwr_out_electrical_watts", res)),
    }


def fastsim_worker(temp_k):
    import fastsim as fsim

    vd = fsim.Vehicle.from_resource(FASTSIM_VEHICLE).to_dict()
    out = {"fastsim_version": fsim.__version__, "vehicle": fastsim_vehicle_params(vd), "cycles": {}}
    for file, _ in CYCLES:
        t, v = read_trace(REPO / "resources" / "drive_cycles" / file)
        cyc = fsim.Cycle.from_dict({"time_seconds": t, "speed_meters_per_second": v, "temp_amb_air_kelvin": [temp_k] * len(t)})
        sd = fsim.SimDrive(fsim.Vehicle.from_resource(FASTSIM_VEHICLE), cyc)
        sd.walk()
        out["cycles"][file] = fastsim_books(sd.to_dict())
    json.dump(out, sys.stdout)


def fastsim_python(given):
    """A Python with fastsim==3.1.0: the one given, else our own venv."""
    if given:
        return given
    venv = REPO / "target" / "fastsim-venv"
    py = venv / "bin" / "python"
    if not py.exists():
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
        subprocess.run([str(py), "-m", "pip", "install", "--quiet", f"fastsim=={FASTSIM_VERSION}"], check=True)
    return str(py)


# ---------------------------------------------------------------- our side


def rotating_mass_factor(p):
    """FASTSim charges ½ n I ω² of the wheels: an equivalent mass n I / r²."""
    return 1.0 + p["num_wheels"] * p["wheel_inertia_kg_m2"] / (p["wheel_radius_m"] ** 2 * p["mass_kg"])


def fastsim_efficiency(p, fraction):
    """FASTSim's curve as it applies it: the value at the grid point at or below."""
    grid, values = p["em_power_fraction"], p["em_efficiency"]
    i = max(k for k, g in enumerate(grid) if g <= fraction) if fraction >= grid[0] else 0
    return values[min(i, len(values) - 1)]


def motor_map_csv(p):
    """Our speed x torque map of FASTSim's power-fraction curve."""
    rows = ["# Generated by scripts/fastsim_crosscheck.py from FASTSim 3.1's 2022 Tesla Model 3 RWD",
            "# eff_interp_achieved (efficiency vs output power / 239 kW, step at the lower grid point).",
            "speed_rpm,torque_nm,efficiency"]
    n_speed = int(MAP_MAX_RPM / MAP_SPEED_STEP_RPM)
    n_torque = int(PEAK_TORQUE_NM / MAP_TORQUE_STEP_NM)
    for i in range(n_speed + 1):
        rpm = i * MAP_SPEED_STEP_RPM
        for j in range(n_torque + 1):
            torque = j * MAP_TORQUE_STEP_NM
            fraction = torque * rpm * 2.0 * 3.141592653589793 / 60.0 / p["em_peak_power_w"]
            rows.append(f"{rpm:g},{torque:g},{fastsim_efficiency(p, min(fraction, 1.0)):.4f}")
    return "\n".join(rows) + "\n"


def vehicle_yaml(p, regen_efficiency):
    k_rot = rotating_mass_factor(p)
    fr = p["em_power_fraction"]
    return f"""# 2022 Tesla Model 3 RWD, built from FASTSim 3.1's `{FASTSIM_VEHICLE}`
# for the cross-check in docs/validation-fastsim.md. Generated by
# scripts/fastsim_crosscheck.py: edit the script, not this file.
#
# Each value and its source (FASTSim = that vehicle file, FASTSim {FASTSIM_VERSION}):
#   mass_kg {p['mass_kg']:g}: FASTSim mass_kilograms (the whole vehicle; cargo_mass_kilograms is {p['cargo_kg'] or 'not set'})
#   drag_coefficient {p['drag_coefficient']:g}, frontal_area_m2 {p['frontal_area_m2']:g}: FASTSim chassis drag_coef, frontal_area_square_meters
#   rolling_resistance_coeff {p['crr']:g}: FASTSim chassis wheel_rr_coef; FASTSim has no rolling speed factor, so rolling_speed_coeff_s_per_m 0
#   wheel_radius_m {p['wheel_radius_m']:g}: FASTSim chassis wheel_radius_meters
#   rotating_mass_factor {k_rot:.6f}: 1 + n I / (r² m) with FASTSim's {p['num_wheels']} wheels of {p['wheel_inertia_kg_m2']:g} kg m²
#   transmission_efficiency {p['transmission_efficiency']:g}: FASTSim transmission eff_interp (both directions)
#   motor map: FASTSim em eff_interp_achieved, efficiency {min(p['em_efficiency']):g}..{max(p['em_efficiency']):g} by output power
#     fraction {fr[0]:g}..{fr[-1]:g} of {p['em_peak_power_w'] / 1000:g} kW (peak_power_kw), written on a speed x torque grid
#     ({VEHICLE_NAME}_motor_map.csv); the curve is the motor with its inverter, so inverter_efficiency 1
#   max_regen_power_kw {p['em_peak_power_w'] / 1000:g}, regen_blend_factor 1, regen_min_speed_ms 0: FASTSim brakes with the
#     motor up to its power limit at any speed (its friction brake took 0 J on all three cycles)
#   regen_efficiency {regen_efficiency:.4f}: transmission {p['transmission_efficiency']:g} x the curve's first value {p['em_efficiency'][0]:g}: FASTSim
#     generates at that value at every braking step (measured, see the report), so one constant fits
#   capacity_kwh {p['battery_energy_j'] / 3.6e6:g}: FASTSim res energy_capacity_joules
#   aux_loads other_w {p['aux_w']:g}: FASTSim pwr_aux_base_watts (the other aux loads are 0)
#   hvac: FASTSim's cabin starts at its {p['cabin_setpoint_k'] - ZERO_C_K:g} degC set-point ({p['cabin_deadband_k']:g} K band) and cools a little
#     at 23 degC (a few W on average, listed in the report); ours is set to 23 degC, the ambient, so it stays off
# Estimates, not in FASTSim's file, with no effect on the terminal energy of these cycles:
#   primary_reduction_ratio {REDUCTION_RATIO:g}: the single-speed ratio as commonly reported; the motor
#     map depends on power only, so the ratio changes nothing
#   peak_torque_nm {PEAK_TORQUE_NM:g}, max_speed_rpm {MAP_MAX_RPM:g}: above what the cycles ask
#   nominal_voltage_v {NOMINAL_VOLTAGE_V:g}, internal_resistance_ohm {INTERNAL_RESISTANCE_OHM:g}: set the battery's internal loss only
vehicle:
  name: "2022 Tesla Model 3 RWD (FASTSim 3.1 parameters)"
  archetype: "fastsim_crosscheck"
  mass_kg: {p['mass_kg']:g}
  payload_kg: 0
  frontal_area_m2: {p['frontal_area_m2']:g}
  drag_coefficient: {p['drag_coefficient']:g}
  wheel_radius_m: {p['wheel_radius_m']:g}
  primary_reduction_ratio: {REDUCTION_RATIO:g}
  transmission_efficiency: {p['transmission_efficiency']:g}
  drivetrain_efficiency: 1.0
  rotating_mass_factor: {k_rot:.6f}

battery:
  model: rint
  capacity_kwh: {p['battery_energy_j'] / 3.6e6:g}
  nominal_voltage_v: {NOMINAL_VOLTAGE_V:g}
  internal_resistance_ohm: {INTERNAL_RESISTANCE_OHM:g}
  soc_init: 0.9

motor:
  model: efficiency_map
  map_file: {VEHICLE_NAME}_motor_map.csv
  peak_power_kw: {p['em_peak_power_w'] / 1000:g}
  peak_torque_nm: {PEAK_TORQUE_NM:g}
  max_speed_rpm: {MAP_MAX_RPM:g}
  max_regen_power_kw: {p['em_peak_power_w'] / 1000:g}
  max_regen_torque_nm: {PEAK_TORQUE_NM:g}
  regen_blend_factor: 1.0
  regen_min_speed_ms: 0.0
  regen_efficiency: {regen_efficiency:.4f}
  min_efficiency: 0.7
  max_efficiency: 0.98
  inverter_efficiency: 1.0

tyre:
  rolling_resistance_coeff: {p['crr']:g}
  rolling_speed_coeff_s_per_m: 0

road_load:
  model: steady_state

hvac:
  cabin_setpoint_c: {AMBIENT_C:g}

aux_loads:
  headlights_w: 0
  adas_w: 0
  infotainment_w: 0
  power_steering_w: 0
  other_w: {p['aux_w']:g}
"""


def testcase_yaml(file, label, rho):
    divisors = "\n".join(f"    {k}: 1" for k in ["battery", "hvac", "aux", "thermal", "coolant"])
    return f"""testcase:
  name: "FASTSim cross-check, {label} at {AMBIENT_C:g} degC"
environment:
  ambient_temp_c: {AMBIENT_C:g}
  air_density_kg_m3: {rho!r}
route:
  mode: drive_cycle
  drive_cycle_file: {file}
simulation:
  dt_s: 1.0
  rate_divisors:
{divisors}
"""


def run_ours(vehron, vehicle, testcase, out):
    cmd = [vehron, "run", "--vehicle", str(vehicle), "--testcase", str(testcase), "--output", str(out), "--json", "--quiet"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"vehron failed ({done.returncode}) on {testcase}:\n{done.stderr}")
    return json.loads(done.stdout)


def our_books(s):
    e = {k: v * 3600.0 for k, v in s["energy_breakdown_wh"].items()}
    return {
        "distance_m": s["distance_km"] * 1000.0,
        "aero_j": e["aero"],
        "rolling_j": e["rolling"],
        "grade_j": e["grade"],
        "inertia_accel_j": e["inertia_accel"],
        "wheel_traction_j": e["wheel_traction"],
        "wheel_braking_j": e["wheel_braking"],
        "drive_j": e["drive"],
        "regen_j": e["regen"],
        "traction_loss_j": e["transmission_loss"] + e["motor_loss"] + e["inverter_loss"],
        "friction_brake_j": e["friction_brake"],
        "aux_j": e["aux"],
        "hvac_j": e["hvac"],
        "terminal_j": e["battery_terminal"],
    }


# ---------------------------------------------------------------- report

# (key, row label, sign in the terminal energy, what explains a gap)
TERMS = [
    ("aero_j", "Aero (wheel)", None, "same ½ ρ Cd A v̄³ at FASTSim's density"),
    ("rolling_j", "Rolling (wheel)", None, "FASTSim g = 9.8 m/s², ours 9.81"),
    ("inertia_accel_j", "Kinetic energy in, incl. wheels (wheel)", None, "same ½ (m + n I/r²) Δv²"),
    ("wheel_traction_j", "Wheel traction (wheel)", None, "sum of the above while driving"),
    ("wheel_braking_j", "Wheel braking (wheel)", None, "kinetic energy left after road load"),
    ("traction_loss_j", "Drivetrain loss while driving", 1, "FASTSim's step curve on our bilinear map"),
    ("drive_j", "Drive (battery terminals)", 1, "wheel traction + drivetrain loss"),
    ("regen_j", "Regen (battery terminals)", -1, "same constant wheel-to-terminal efficiency"),
    ("friction_brake_j", "Friction braking", None, "both brake with the motor only"),
    ("aux_j", "Aux (battery terminals)", 1, "250 W for the same time"),
    ("hvac_j", "HVAC (battery terminals)", 1, "FASTSim's cabin starts at 22 °C and cools a little; ours stays off"),
]


def per_100km(joules, distance_m):
    return joules / 3.6e6 / (distance_m / 1e5)


def summary_table(rows):
    out = ["| Cycle | FASTSim 3.1 kWh/100 km | VEHRON-rs kWh/100 km | Gap | Within 2 % |", "|---|---:|---:|---:|:---:|"]
    for label, fs, ours in rows:
        a, b = per_100km(fs["terminal_j"], fs["distance_m"]), per_100km(ours["terminal_j"], ours["distance_m"])
        gap = 100.0 * (b - a) / a
        out.append(f"| {label} | {a:.3f} | {b:.3f} | {gap:+.2f} % | {'yes' if abs(gap) <= GOAL_PCT else 'no'} |")
    return out


def term_table(label, fs, ours):
    total = per_100km(fs["terminal_j"], fs["distance_m"])
    out = [f"**{label}** (distance FASTSim {fs['distance_m'] / 1000:.3f} km, ours {ours['distance_m'] / 1000:.3f} km)", "",
           "| Term | FASTSim kWh/100 km | Ours kWh/100 km | Difference | Share of the terminal gap | Why they differ |",
           "|---|---:|---:|---:|---:|---|"]
    for key, name, sign, why in TERMS:
        a, b = per_100km(fs[key], fs["distance_m"]), per_100km(ours[key], ours["distance_m"])
        share = f"{100.0 * sign * (b - a) / total:+.2f} %" if sign else ""
        out.append(f"| {name} | {a:.3f} | {b:.3f} | {b - a:+.3f} | {share} | {why} |")
    a, b = total, per_100km(ours["terminal_j"], ours["distance_m"])
    out.append(f"| **Battery terminals** | **{a:.3f}** | **{b:.3f}** | **{b - a:+.3f}** | **{100.0 * (b - a) / a:+.2f} %** | drive + aux + HVAC − regen |")
    return out + [""]


def report(data, rows, regen_efficiency):
    p = data["vehicle"]
    fs_regen = {label: fs["regen_j"] / fs["wheel_braking_j"] for label, fs, _ in rows}
    rho = data["cycles"][CYCLES[0][0]]["air_density_kg_m3"]
    lines = [
        "# Cross-check against FASTSim 3.1",
        "",
        "Generated by `scripts/fastsim_crosscheck.py` (FASTSim " + data["fastsim_version"] + " in its own virtual environment);",
        "do not edit by hand. Not part of the test command.",
        "",
        f"FASTSim's `{FASTSIM_VEHICLE}` and our `resources/vehicles/{VEHICLE_NAME}.yaml`, built from the same",
        "parameters (its header names the source of each value), drive the same 1 Hz traces (our",
        f"`resources/drive_cycles/`) at {AMBIENT_C:g} °C. Ours steps at 1 s, as FASTSim does, with FASTSim's",
        f"conventions set by the road-load options: air density {rho[0]:.4f} kg/m³ (the one FASTSim's drag power",
        "implies, ½ ρ Cd A v̄³; constant on each cycle), no rolling speed factor, the wheels' inertia as a rotating",
        f"mass factor of {rotating_mass_factor(p):.5f}. Energy is at the battery terminals (FASTSim `pwr_out_electrical`,",
        "our `battery_terminal`), so neither battery's internal loss enters.",
        "",
    ]
    lines += summary_table(rows)
    lines += [
        "",
        "## Term by term",
        "",
        "Each figure is the term's energy over the cycle divided by that tool's distance. The share",
        "column is the term's part of the terminal gap, as a percentage of FASTSim's terminal figure.",
        "",
    ]
    for label, fs, ours in rows:
        lines += term_table(label, fs, ours)
    eff = ", ".join(f"{label} {v:.4f}" for label, v in fs_regen.items())
    shares = {key: [100.0 * sign * (ours[key] / ours["distance_m"] - fs[key] / fs["distance_m"]) / (fs["terminal_j"] / fs["distance_m"]) for _, fs, ours in rows] for key, _, sign, _ in TERMS if sign}
    span = lambda key: " / ".join(f"{x:+.2f} %" for x in shares[key])  # noqa: E731
    cycles = " / ".join(label for label, _, _ in rows)
    lines += [
        "## What remains",
        "",
        f"Shares of the gap on {cycles}:",
        "",
        f"- **HVAC ({span('hvac_j')}).** FASTSim's cabin starts at its {p['cabin_setpoint_k'] - ZERO_C_K:g} °C set-point, warms toward",
        f"  the {AMBIENT_C:g} °C ambient past its {p['cabin_deadband_k']:g} K band and then cools: a few watts on average. Our cabin",
        "  starts at the ambient with the set-point there, so its HVAC stays off. Not tuned away: the two",
        "  cabin models differ, and a set-point below the ambient would make ours cool from the start.",
        f"- **Drivetrain loss while driving ({span('traction_loss_j')}).** FASTSim's motor efficiency is a step function",
        "  of output power over peak power; our map holds it on a speed x torque grid and interpolates",
        "  bilinearly, so in a cell that straddles a step the efficiency lies between the two values.",
        "- **Rolling (part of drive).** FASTSim takes g = 9.8 m/s², we 9.81: 0.10 % more rolling force;",
        "  we keep FASTSim's published Crr rather than fold the constant into it.",
        f"- **Regen ({span('regen_j')}).** FASTSim's wheel-to-terminal regen efficiency was {eff}:",
        f"  transmission {p['transmission_efficiency']:g} x {p['em_efficiency'][0]:g}, its curve's first value, at every braking step",
        f"  whatever the power. Ours is that constant ({regen_efficiency:.4f}), so only rounding is left.",
        "- **Aero, kinetic energy, aux** agree to rounding: the same density, the same mean speed per",
        "  second, the wheels' inertia as FASTSim charges it, 250 W for the same duration.",
        "",
    ]
    return "\n".join(lines)


def regen_efficiency_of(p):
    """Transmission x the curve's first value: FASTSim's runs show every
    generating step at that value (its effective wheel-to-terminal regen
    efficiency is exactly this product on all three cycles, see the report)."""
    return p["transmission_efficiency"] * p["em_efficiency"][0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fastsim-python", help="a Python with fastsim==3.1.0 (default: make target/fastsim-venv)")
    ap.add_argument("--vehron", default=str(REPO / "target" / "release" / "vehron"), help="the vehron binary")
    ap.add_argument("--output", default=str(OUTPUT), help="the Markdown file to write")
    ap.add_argument("--fastsim-worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.fastsim_worker:
        return fastsim_worker(AMBIENT_C + ZERO_C_K)
    if not Path(args.vehron).is_file():
        sys.exit(f"no vehron binary at {args.vehron}: run `cargo build --release --bin vehron` or pass --vehron")
    py = fastsim_python(args.fastsim_python)
    done = subprocess.run([py, str(Path(__file__).resolve()), "--fastsim-worker"], capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"FASTSim run failed:\n{done.stderr}")
    data = json.loads(done.stdout)
    p = data["vehicle"]
    regen_eff = regen_efficiency_of(p)
    VEHICLE_YAML.write_text(vehicle_yaml(p, regen_eff))
    MOTOR_MAP.write_text(motor_map_csv(p))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for file, label in CYCLES:
            fs = data["cycles"][file]
            if not fs["trace_met"]:
                sys.exit(f"FASTSim did not follow the {label} trace")
            rho = fs["air_density_kg_m3"]
            if len(rho) != 1:
                sys.exit(f"FASTSim's air density was not constant on {label}: {rho}")
            testcase = Path(tmp) / f"{Path(file).stem}.yaml"
            testcase.write_text(testcase_yaml(file, label, rho[0]))
            ours = our_books(run_ours(args.vehron, VEHICLE_YAML, testcase, Path(tmp) / "out"))
            rows.append((label, fs, ours))
    text = report(data, rows, regen_eff)
    Path(args.output).write_text(text)
    print(text)


if __name__ == "__main__":
    main()
