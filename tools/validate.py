#!/usr/bin/python3
"""Reruns the validation cases and rewrites the generated tables of docs/validation.md.

Usage: /usr/bin/python3 tools/validate.py [--pebsim build/pebsim] [--quick] [--only NAME ...]
       (or `make validate`, `make validate VALIDATE_ARGS=--quick`)

Every table of docs/validation.md between the markers
    <!-- begin generated: NAME -->  ...  <!-- end generated: NAME -->
is rewritten from the outputs of the runs below (results/validate/<run>/), stamped with the date,
the commit and the machine. The prose around the markers is the team's; it cites the tables.
  flow-cases        the paper's two flow cases on the de Klerk porosity field (seconds)
  grid-convergence  flow case 1 on the paper's grid and on half and a quarter of its spacing,
                    with the observed order and a Richardson estimate (a minute)
  mini              the coupled CI twin cases/mini/fhr-coupled.toml (seconds)
  default           cases/coupled-default.toml, the case of `make run` (a minute)
  case1, case2      the paper's coupled cases, 30,000 pebbles (minutes each; left out by --quick)
  case1-friction    case 1 with graphite's mu(T) beside mu = 0.2 (reuses case1's run; long)
Figures of case 1 and 2 are copied to docs/images/case1/ and docs/images/case2/.
numpy only (Debian python3-numpy).
"""
import argparse
import datetime
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import time
import tomllib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import read_csv  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "validation.md")
OUT = os.path.join(ROOT, "results", "validate")


# ---------------------------------------------------------------------------------------------
# Running pebsim


REUSE = False  # --reuse: tables from the outputs already in results/validate/ (no run)


def run(pebsim, sub, case_text_or_path, name, threads):
    """Runs `pebsim SUB CASE --output results/validate/NAME` and returns (summary, folder, wall)."""
    folder = os.path.join(OUT, name)
    done = os.path.join(folder, "summary.json")
    if REUSE and os.path.exists(done):
        with open(done) as f:
            s = json.load(f)
        if s.get("status") == "completed":
            print(f"validate: reusing {folder}", flush=True)
            return s, folder, s.get("wall_time_s", float("nan"))
    case = case_text_or_path
    if "\n" in case:  # a case text: written beside the outputs' parent folder
        os.makedirs(OUT, exist_ok=True)
        case = os.path.join(OUT, name + ".toml")
        with open(case, "w") as f:
            f.write(case_text_or_path)
    cmd = [pebsim, sub, case, "--output", folder, "--threads", str(threads)]
    if sub == "run":
        cmd.append("--quiet")
    print("validate:", " ".join(cmd), flush=True)
    t0 = time.time()
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.time() - t0
    if r.returncode != 0:
        sys.exit(f"validate: {' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f), folder, wall


def with_grid(text, dr, dz):
    """The case text with [fluid.grid] dr and dz replaced."""
    text, n1 = re.subn(r"(?m)^dr\s*=\s*[0-9.eE+-]+", f"dr = {dr!r}", text, count=1)
    text, n2 = re.subn(r"(?m)^dz\s*=\s*[0-9.eE+-]+", f"dz = {dz!r}", text, count=1)
    if n1 != 1 or n2 != 1:
        sys.exit("validate: the grid-convergence case has no [fluid.grid] dr/dz lines")
    return text


# ---------------------------------------------------------------------------------------------
# Quantities from the outputs


def wall_column_ratio(folder, summary, width, z_range=(0.3, 1.5)):
    """Mean superficial u_z in the outer annulus of `width` over the mean of the whole section,
    volume-weighted over cells with centres in z_range: the wall channelling of the bed."""
    f = read_csv(os.path.join(folder, "fields.csv"))
    r, z, u, eps = f["r_m"], f["z_m"], f["u_z_m_s"], f["porosity"]
    dr = summary["grid_dr_m"]
    sel = (z >= z_range[0]) & (z <= z_range[1]) & (eps < 0.999)
    out = {}
    for zc in np.unique(z[sel]):
        s = sel & (z == zc)
        rw = r[s].max() + dr / 2  # the bed's outer radius at this height
        w = r[s] * dr  # 2 pi r dr dz, constants cancel
        wall = s.copy()
        wall[s] = r[s] > rw - width
        out[zc] = (np.sum((u * r * dr)[wall]) / np.sum((r * dr)[wall])) / (np.sum(u[s] * w) / np.sum(w))
    return float(np.mean(list(out.values())))


def active_core(pebsim, case):
    """(radius, z_bottom, z_top) of the case's active core, as `pebsim check` resolves it."""
    r = subprocess.run([pebsim, "check", case], cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"validate: pebsim check {case} failed:\n{r.stdout}{r.stderr}")
    m = re.search(r"# active core: r <= (\S+) m, (\S+) m <= z <= (\S+) m", r.stdout)
    if m:  # a flow case
        return tuple(float(x) for x in m.groups())
    core = tomllib.loads(r.stdout.split("\n", 1)[1]).get("geometry", {}).get("active_core", {})
    return core.get("radius", 0.9), core.get("z_bottom", 0.0), core.get("z_top", 1.8)


def mean_surface_minus_fluid(folder, core):
    """Solid-volume-weighted mean T_s - T_f over the cells of the active core (centres inside)."""
    f = read_csv(os.path.join(folder, "fields.csv"))
    radius, z0, z1 = core
    s = (f["r_m"] <= radius) & (f["z_m"] >= z0) & (f["z_m"] <= z1) & (f["porosity"] < 0.9)
    s &= np.isfinite(f["solid_temperature_k"])  # NaN: no solid in the cell
    w = (f["r_m"] * (1 - f["porosity"]))[s]
    return float(np.sum(w * (f["solid_temperature_k"] - f["fluid_temperature_k"])[s]) / np.sum(w))


# ---------------------------------------------------------------------------------------------
# Tables


def fmt(v, digits=6):
    if isinstance(v, str):
        return v
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return f"{v:,}"
    a = abs(v)
    if a != 0 and (a < 1e-3 or a >= 1e6):
        return f"{v:.2e}"
    return f"{v:.{digits}g}" if a < 1000 else f"{v:.1f}"  # 814.942 K, 1651.5 Pa


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


FLOW_ROWS = [
    ("mixed outlet T_f [K]", "outlet_mixed_temperature_k"),
    ("max T_f [K]", "max_fluid_temperature_k"),
    ("max pebble surface T_s [K]", "max_pebble_surface_temperature_k"),
    ("max T_s - T_f [K]", "max_surface_minus_fluid_k"),
    ("frictional drop, active core [Pa]", "active_core_frictional_pressure_drop_pa"),
    ("frictional drop, inlet to outlet [Pa]", "frictional_pressure_drop_pa"),
    ("total drop (with hydrostatics) [Pa]", "pressure_drop_pa"),
    ("wall heat loss [W]", "wall_heat_loss_w"),
    ("energy balance relative error", "energy_balance_relative_error"),
]


def flow_cases(args):
    cols, rows = [], []
    for name, path in [("case 1", "cases/fhr-flow-case1.toml"), ("case 2", "cases/fhr-flow-case2.toml")]:
        s, folder, wall = run(args.pebsim, "flow", path, "flow-" + name.replace(" ", ""), args.threads)
        s["mean_surface_minus_fluid"] = mean_surface_minus_fluid(folder, active_core(args.pebsim, path))
        s["wall_s"] = wall
        cols.append(s)
    keys = FLOW_ROWS + [("mean T_s - T_f in the active core [K]", "mean_surface_minus_fluid"),
                        ("iterations (flow + energy)", None), ("wall time [s]", "wall_s")]
    for label, key in keys:
        if key is None:
            rows.append([label] + [f"{c['solver_flow_iterations']} + {c['solver_energy_iterations']}" for c in cols])
        else:
            rows.append([label] + [c.get(key) for c in cols])
    return table(["quantity", "flow case 1 (198.5 kg/s)", "flow case 2 (49.625 kg/s)"], rows)


def grid_convergence(args):
    with open(os.path.join(ROOT, "cases/fhr-flow-case1.toml")) as f:
        text = f.read()
    dr0, dz0 = 0.1125, 3.0 / 21  # the grid of the case file (dz = 0.144 rounds to 21 rows of 3.0 m)
    results = []
    for k, level in enumerate(["h", "h/2", "h/4"]):
        n = 2**k
        s, folder, wall = run(args.pebsim, "flow", with_grid(text, dr0 / n, dz0 / n), f"grid-{n}", args.threads)
        s["wall_column_ratio"] = wall_column_ratio(folder, s, dr0)
        results.append((level, s))
    quantities = [
        ("mixed outlet T_f [K]", "outlet_mixed_temperature_k"),
        ("max pebble surface T_s [K]", "max_pebble_surface_temperature_k"),
        ("max T_f [K]", "max_fluid_temperature_k"),
        ("frictional drop, active core [Pa]", "active_core_frictional_pressure_drop_pa"),
        ("frictional drop, inlet to outlet [Pa]", "frictional_pressure_drop_pa"),
        ("total drop [Pa]", "pressure_drop_pa"),
        ("wall-column u_z / section mean", "wall_column_ratio"),
    ]
    rows = []
    for label, key in quantities:
        f1, f2, f3 = (r[1][key] for r in results)  # coarse, medium, fine
        order, extrap = "-", "-"
        d21, d32 = f2 - f1, f3 - f2
        if d21 != 0 and d32 != 0 and d32 / d21 > 0:
            p = math.log(d21 / d32) / math.log(2.0)
            order = f"{p:.2f}"
            # Richardson's estimate only in (roughly) the asymptotic range of a 1st/2nd-order scheme.
            extrap = fmt(f3 + d32 / (2.0**p - 1.0), 6) if 0.5 <= p <= 4.0 else "not asymptotic"
        elif d32 == 0:
            order = "converged"
            extrap = fmt(f3, 6)
        else:
            order = "oscillating"
        rows.append([label, fmt(f1, 6), fmt(f2, 6), fmt(f3, 6), order, extrap])
    cells = [f"{r[1]['grid_radial_cells']} x {r[1]['grid_axial_cells']}" for r in results]
    header = ["quantity"] + [f"{lvl} ({c} cells)" for (lvl, _), c in zip(results, cells)]
    return table(header + ["observed order", "Richardson estimate"], rows)


COUPLED_ROWS = [
    ("pebbles", "pebbles"),
    ("DEM steps", "dem_steps"),
    ("exchanges", "coupling.exchanges"),
    ("simulated time [s]", "simulated_time_s"),
    ("converged", "coupling.converged"),
    ("bulk packing fraction", "bulk_packing_fraction"),
    ("bed bottom / top z [m]", None),
    ("max overlap / radius", "max_overlap_over_radius"),
] + FLOW_ROWS + [
    ("mean T_s - T_f in the active core [K]", "mean_surface_minus_fluid"),
    ("max fuel temperature [K] (docs/fuel.md)", "max_fuel_temperature_k"),
    ("max TRISO kernel temperature [K]", "max_kernel_temperature_k"),
    ("simd target", "simd"),
    ("wall time [s]", "wall_time_s"),
    ("DEM wall time [s]", "dem_wall_time_s"),
    ("coolant exchanges wall time [s]", "exchange_wall_time_s"),
]


def lookup(s, key):
    for part in key.split("."):
        if not isinstance(s, dict) or part not in s:
            return None
        s = s[part]
    return s


GAS_ROWS = [
    ("bed outlet T_f [K] (before the bypass mixes in)", "bed_outlet_temperature_k"),
    ("bypass flow [kg/s]", "bypass_mass_flow_kg_s"),
    ("helium density max / min [kg/m^3]", "density_range"),
    ("fuel / graphite pebbles", "kind_counts"),
]


def coupled(args, name, path, figures_to=None, extra_rows=()):
    s, folder, wall = run(args.pebsim, "run", path, name, args.threads)
    s["mean_surface_minus_fluid"] = mean_surface_minus_fluid(folder, active_core(args.pebsim, path))
    s["density_range"] = f"{fmt(s.get('coolant_density_max_kg_m3'))} / {fmt(s.get('coolant_density_min_kg_m3'))}"
    kinds = s.get("pebbles_per_kind") or {}
    s["kind_counts"] = f"{kinds.get('fuel', '-')} / {kinds.get('graphite', '-')}"
    rows = []
    for label, key in list(COUPLED_ROWS) + list(extra_rows):
        if key is None:
            rows.append([label, f"{fmt(s.get('bed_bottom_z_m'))} / {fmt(s.get('bed_top_z_m'))}"])
        else:
            v = lookup(s, key)
            rows.append([label, "yes" if v is True else "no" if v is False else v])
    if figures_to:
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools/plot_coupled.py"), folder], check=True)
        dest = os.path.join(ROOT, "docs", "images", figures_to)
        os.makedirs(dest, exist_ok=True)
        for png in ("porosity_radial.png", "temperatures.png", "velocity_radial.png",
                    "convergence.png", "coolant.png", "fuel_temperatures.png"):
            src = os.path.join(folder, "figures", png)
            if os.path.exists(src):
                shutil.copy(src, os.path.join(dest, png))
    return table(["quantity", f"pebsim ({path})"], rows)


HOT_FRICTION = "[[300.0, 0.55], [873.0, 0.33]]"  # graphite on graphite, Vergari et al. (2023)


def with_friction_table(text):
    """Case 1's text with mu(T) of graphite for the pebble and (by default) the wall contacts."""
    if "friction = 0.2" not in text or "\n[dem]\n" not in text:
        sys.exit("validate: cases/fhr-case1.toml no longer has '[dem]' and 'friction = 0.2'")
    text = text.replace("friction = 0.2", f"friction_table = {HOT_FRICTION}", 1)
    return text.replace("\n[dem]\n", "\n[dem]\ntemperature = 773.0   # K, until the first exchange\n", 1)


def near_wall_porosity(folder, diameter=0.06, z_range=(0.3, 1.5)):
    """Mean porosity within one pebble diameter of the cylinder wall over z_range (radial
    profiles of porosity_radial.csv at the [output] porosity_heights)."""
    t = read_csv(os.path.join(folder, "porosity_radial.csv"))
    z, d, eps = t["z_m"], t["distance_from_wall_m"], t["porosity"]
    sel = (z >= z_range[0]) & (z <= z_range[1]) & (d <= diameter)
    return float(np.mean(eps[sel])) if np.any(sel) else float("nan")


FRICTION_ROWS = [
    ("contact friction min / mean / max", None),
    ("converged", "coupling.converged"),
    ("simulated time [s]", "simulated_time_s"),
    ("bulk packing fraction", "bulk_packing_fraction"),
    ("porosity within 1 d of the wall, z 0.3-1.5 m", "near_wall_porosity"),
    ("bed bottom z [m]", "bed_bottom_z_m"),
    ("force on the outlet screen (ceiling) F_z [N]", "wall_loads.ceiling_z_n"),
    ("force on the side walls (cylinder, cone, chute) F_z [N]", "wall_loads.side_z_n"),
    ("pressure drop [Pa]", "pressure_drop_pa"),
    ("frictional pressure drop [Pa]", "frictional_pressure_drop_pa"),
    ("mixed outlet temperature [K]", "outlet_mixed_temperature_k"),
    ("max pebble-surface (solid) temperature [K]", "max_solid_temperature_k"),
    ("max fuel temperature [K]", "max_fuel_temperature_k"),
    ("wall time [s]", "wall_time_s"),
]


def friction_demo(args):
    """Case 1 with mu = 0.2 (its own section's run, reused when complete) beside case 1 with the
    graphite table mu(T) (issue 15's demonstration)."""
    with open(os.path.join(ROOT, "cases", "fhr-case1.toml")) as f:
        text = f.read()
    global REUSE
    keep, REUSE = REUSE, True  # the mu = 0.2 run is case 1's own: reused when it completed
    base = run(args.pebsim, "run", "cases/fhr-case1.toml", "case1", args.threads)
    REUSE = keep
    hot = run(args.pebsim, "run", with_friction_table(text), "case1-friction", args.threads)
    columns = []
    for s, folder, _ in (base, hot):
        s["near_wall_porosity"] = near_wall_porosity(folder)
        col = []
        for label, key in FRICTION_ROWS:
            if key is None:
                col.append(" / ".join(fmt(s.get(k), 3) for k in
                                      ("contact_friction_min", "contact_friction_mean",
                                       "contact_friction_max")))
            else:
                v = lookup(s, key)
                col.append("yes" if v is True else "no" if v is False else v)
        columns.append(col)
    rows = [[label, a, b] for (label, _), a, b in zip(FRICTION_ROWS, *columns)]
    return table(["quantity", "mu = 0.2 (cases/fhr-case1.toml)",
                  f"mu(T) = {HOT_FRICTION} (pebbles and walls)"], rows)


SECTIONS = {
    "flow-cases": (False, flow_cases),
    "grid-convergence": (False, grid_convergence),
    "mini": (False, lambda a: coupled(a, "mini", "cases/mini/fhr-coupled.toml")),
    "mini-helium": (False, lambda a: coupled(a, "mini-helium", "cases/mini/htr10-coupled.toml",
                                             extra_rows=GAS_ROWS)),
    "htr10": (True, lambda a: coupled(a, "htr10", "cases/htr10-full-power.toml", "htr10",
                                      extra_rows=GAS_ROWS)),
    "default": (False, lambda a: coupled(a, "default", "cases/coupled-default.toml")),
    "case1": (True, lambda a: coupled(a, "case1", "cases/fhr-case1.toml", "case1")),
    "case2": (True, lambda a: coupled(a, "case2", "cases/fhr-case2.toml", "case2")),
    "case1-friction": (True, friction_demo),
}


# ---------------------------------------------------------------------------------------------
# The document


def stamp(pebsim, threads):
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip() or "unknown"
    # docs/validation.md itself is rewritten section by section, and docs/images/ holds the runs'
    # own figures: not local changes of the code.
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", ".",
                            ":(exclude)docs/validation.md", ":(exclude)docs/images"], cwd=ROOT,
                           capture_output=True, text=True).stdout.strip()
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            names = [ln.split(":", 1)[1].strip() for ln in f if ln.startswith("model name")]
        if names:
            cpu = names[0]
    except OSError:
        pass
    today = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    return (f"*Generated by `make validate` on {today}, commit {commit}{' (with local changes)' if dirty else ''}, "
            f"{cpu}, {os.cpu_count()} cores, {threads} threads"
            f"{' (tables from the outputs already in results/validate/, not rerun)' if REUSE else ''}.*")


def rewrite(doc_text, name, body):
    begin, end = f"<!-- begin generated: {name} -->", f"<!-- end generated: {name} -->"
    pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
    if not pattern.search(doc_text):
        sys.exit(f"validate: docs/validation.md has no '{begin}' ... '{end}' markers")
    return pattern.sub(lambda _: f"{begin}\n{body}\n{end}", doc_text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pebsim", default=os.path.join(ROOT, "build", "pebsim"))
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--quick", action="store_true", help="leave out the 30,000-pebble cases")
    ap.add_argument("--only", nargs="+", choices=sorted(SECTIONS), help="these sections only")
    ap.add_argument("--reuse", action="store_true",
                    help="rewrite the tables from the completed outputs in results/validate/ (no rerun)")
    args = ap.parse_args()
    global REUSE
    REUSE = args.reuse
    args.pebsim = os.path.abspath(args.pebsim)
    if not os.path.exists(args.pebsim):
        sys.exit(f"validate: no pebsim binary at {args.pebsim}; build it first (make build)")
    names = args.only or [n for n, (long_run, _) in SECTIONS.items() if not (long_run and args.quick)]
    with open(DOC) as f:
        doc = f.read()
    for name in names:
        body = SECTIONS[name][1](args)
        doc = rewrite(doc, name, stamp(args.pebsim, args.threads) + "\n\n" + body)
        with open(DOC, "w") as f:  # after each section: a later failure keeps the earlier tables
            f.write(doc)
        print(f"validate: {name} written into docs/validation.md", flush=True)


if __name__ == "__main__":
    main()
