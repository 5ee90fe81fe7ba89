#!/usr/bin/env python3
"""Writes docs/stability.md from the stability matrix's data and the prose template.

  bench/stability_report.py [--cells CSV] [--data JSON] [--template MD.in] [--out MD]

The numbers come from build/bench/stability_matrix (docs/stability_cells.csv, every cell, and
docs/stability_data.json, the rest it measured); the prose from bench/stability_report.md.in,
whose $names this script fills. Where a sentence of the prose states a fact about the numbers
(that a count is zero, that one scheme beats another), the script checks it and stops with the
sentence to rewrite when the data no longer supports it. Standard library only.
"""
import argparse
import csv
import json
import math
import os
import string
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The tool's steppers first (SafeNewmarkStepper with a budget of 1 or 5 Newton iterations,
# central differences), then the plain NewmarkStepper the comparison rows measure.
SCHEMES = ("safe1", "safe5", "expl", "plain1", "plain5")
TOOL_SCHEMES = ("safe1", "safe5", "expl")
IMPLICIT = ("safe1", "safe5")
SCHEME_NAMES = {
    "safe1": "safe step, budget 1 Newton",
    "safe5": "safe step, budget 5 Newton",
    "expl": "explicit",
    "plain1": "plain Newmark, 1 Newton",
    "plain5": "plain Newmark, 5 Newton",
}


class ClaimError(Exception):
    pass


def claim(ok, sentence):
    """A fact the prose states; a false one names the sentence to rewrite."""
    if not ok:
        raise ClaimError(f"the data no longer supports: \"{sentence}\"; rewrite it in "
                         "bench/stability_report.md.in")


def sci(x, digits=1):
    if x is None or math.isnan(x):
        return "—"
    if x == 0:
        return "0"
    return f"{x:.{digits}e}"


def num(x, digits=3):
    if x is None or math.isnan(x):
        return "—"
    return f"{x:.{digits}g}"


def e_name(E):
    return f"1e{round(math.log10(E))}"


def mat_name(E, nu, plane):
    return f"E = {e_name(E)} Pa, ν = {num(nu)}" + (" (plane strain)" if plane == "strain" else "")


class Cell:
    INT = ("steps", "diverged_at", "fallbacks", "full_fail_step", "flagged", "over_budget_steps",
           "finite", "stable", "silent_energy", "silent_error", "full_inverted", "full_fine",
           "steps_done")
    TEXT = ("plane", "scheme", "status", "full_status")

    def __init__(self, row):
        for k, v in row.items():
            if k in self.TEXT:
                setattr(self, k, v)
            elif k in self.INT:
                setattr(self, k, int(v))
            else:
                setattr(self, k, float(v))
        for k in ("stable", "finite", "flagged", "silent_energy", "silent_error", "full_inverted",
                  "full_fine"):
            setattr(self, k, bool(getattr(self, k)))
        self.q_ratio = self.max_q / self.linear_q
        self.diverged = self.status == "diverged"
        self.full_ok = self.full_status == "ok"
        self.full_strain_meaningful = self.full_status != "blows up"
        self.silent = self.silent_energy or self.silent_error

    def material(self):
        return mat_name(self.E, self.nu, self.plane)

    def red_status(self):
        if self.diverged:
            return f"**diverged @{self.diverged_at}**"
        if not self.finite:
            return "**non-finite**"
        if not self.stable:
            return "**unbounded**"
        return "ok"


class Matrix:
    def __init__(self, cells, data):
        self.cells = cells
        self.data = data
        self.setup = data["setup"]
        self.index = {(c.E, c.nu, c.plane, c.dt, c.level, c.scheme): c for c in cells}

    def cell(self, E, nu, dt, level, scheme, plane="stress"):
        return self.index.get((E, nu, plane, dt, level, scheme))

    def material(self, E, nu, plane="stress"):
        for m in self.data["materials"]:
            if m["E"] == E and m["nu"] == nu and m["plane"] == plane:
                return m
        return None

    def stable_up_to(self, scheme, level):
        """The largest dt·ω1 below which every plane-stress cell of a level is stable."""
        cells = [c for c in self.cells
                 if c.plane == "stress" and c.scheme == scheme and c.level == level]
        first_bad = min((c.dt_omega1 for c in cells if not c.stable), default=math.inf)
        ok = max((c.dt_omega1 for c in cells if c.dt_omega1 < first_bad), default=0.0)
        return ok, first_bad


def joined(items, empty="none"):
    return "; ".join(items) if items else empty


def comparison(mx):
    rows = ["| scheme | cells | stable | flagged | silent (energy) | silent (error), full inverted "
            "| silent (error), full fine | unstable, full fine | Newton/step | µs/step |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    stats = {}
    for sc in SCHEMES:
        cs = [c for c in mx.cells if c.scheme == sc]
        steps = sum(c.steps_done for c in cs)
        error_only = [c for c in cs if c.silent_error and not c.silent_energy]
        s = {
            "cells": len(cs),
            "stable": sum(c.stable for c in cs),
            "flagged": sum(c.flagged for c in cs),
            "silent_energy": sum(c.silent_energy for c in cs),
            "silent_error_inverted": sum(c.full_inverted for c in error_only),
            "silent_error_fine": sum(not c.full_inverted for c in error_only),
            "unstable_full_fine": sum(not c.stable and c.full_fine for c in cs),
            "newton": sum(c.newton_total for c in cs) / max(1, steps),
            "us": 1e6 * sum(c.seconds for c in cs) / max(1, steps),
        }
        stats[sc] = s
        newton = "—" if sc == "expl" else num(s["newton"])
        rows.append(f"| {SCHEME_NAMES[sc]} | {s['cells']} | {s['stable']} | {s['flagged']} | "
                    f"{s['silent_energy']} | {s['silent_error_inverted']} | "
                    f"{s['silent_error_fine']} | {s['unstable_full_fine']} | {newton} | "
                    f"{num(s['us'])} |")
    return "\n".join(rows), stats


def time_scales(mx):
    dts = mx.setup["dts"]
    rows = ["| material | f1 (Hz) | 2/ω_max reduced (s) | 2/ω_max full (s) |"
            + "".join(f" dt = {sci(dt, 0)} |" for dt in dts),
            "| --- | ---: | ---: | ---: |" + " ---: |" * len(dts)]
    for m in mx.data["materials"]:
        row = (f"| {mat_name(m['E'], m['nu'], m['plane'])} | {num(m['f1_hz'])} | "
               f"{sci(m['dt_crit_red'], 2)} | {sci(m['dt_crit_full'], 2)} |")
        for dt, n in zip(dts, m["steps"]):
            row += f" {n} ({num(n * dt / m['period'], 2)}) |"
        rows.append(row)
    return "\n".join(rows)


def product_map(mx):
    levels = mx.setup["levels"]
    rows = ["| E (Pa) | dt (s) | dt·ω1 | dt·ω_max |"
            + "".join(f" {sc} s={num(lv)} |" for sc in TOOL_SCHEMES for lv in levels),
            "| --- | ---: | ---: | ---: |" + " :-: |" * (len(TOOL_SCHEMES) * len(levels))]
    for E in mx.setup["youngs"]:
        m03 = mx.material(E, 0.3)
        if not m03:
            continue
        for dt in mx.setup["dts"]:
            row = (f"| {e_name(E)} | {sci(dt, 0)} | {num(dt * 2 * math.pi * m03['f1_hz'], 2)} | "
                   f"{num(dt * m03['omega_max_red'], 2)} |")
            for sc in TOOL_SCHEMES:
                for lv in levels:
                    cs = [c for c in mx.cells if c.E == E and c.plane == "stress" and c.dt == dt
                          and c.level == lv and c.scheme == sc]
                    st = sum(c.stable for c in cs)
                    row += " ● |" if st == len(cs) else (" ○ |" if st == 0 else " ◐ |")
            rows.append(row)
    return "\n".join(rows)


def cell_row(c):
    strain = num(c.full_max_strain) if c.full_strain_meaningful else "—"
    stretch = num(c.full_min_stretch) if c.full_strain_meaningful else "—"
    det = "—"
    if c.full_strain_meaningful:
        det = num(c.full_min_detF)
        if c.full_min_detF <= 0:
            det = f"**{det}**"
    full = "ok" if c.full_ok else f"{c.full_status} @{c.full_fail_step}"
    return (f"| {c.scheme} | {c.red_status()} | {c.fallbacks} | {c.over_budget_steps} | "
            f"{num(c.q_ratio)} | {sci(c.drift)} | {sci(c.error_vs_full)} | {full} | {strain} | "
            f"{stretch} | {det} |")


CELL_HEAD = ("| scheme | status | fb | ob | ‖q‖/‖q_lin‖ | drift | error | full | full max strain "
             "| full min stretch | full min det F |")
CELL_RULE = "| --- | --- | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: |"


def main_table(mx, level):
    rows = ["| E (Pa) | dt (s) " + CELL_HEAD, "| --- | ---: " + CELL_RULE]
    for E in mx.setup["youngs"]:
        for dt in mx.setup["dts"]:
            for sc in TOOL_SCHEMES:
                c = mx.cell(E, 0.3, dt, level, sc)
                if c:
                    rows.append(f"| {e_name(E)} | {sci(dt, 0)} " + cell_row(c))
    return "\n".join(rows)


def statics_of(mx):
    return {s["level"]: s for s in mx.data["statics"]}


def load_sweep(mx):
    ref = mx.material(1e7, 0.3)
    statics = statics_of(mx)
    rows = ["| s | static max strain | static min det F | dt (s) " + CELL_HEAD,
            "| ---: | ---: | ---: | ---: " + CELL_RULE]
    for lv in mx.setup["levels"]:
        st = statics[lv]
        s_strain = num(st["max_strain"]) if st["ok"] else f"fails past {num(st['reached'])}"
        s_det = "—"
        if st["ok"]:
            s_det = num(st["min_det"])
            if st["min_det"] <= 0:
                s_det = f"**{s_det}**"
        for dt in (1e-4, 1e-3):
            for sc in TOOL_SCHEMES:
                if sc == "expl" and dt > ref["dt_crit_red"]:
                    continue
                c = mx.cell(1e7, 0.3, dt, lv, sc)
                if c:
                    rows.append(f"| {num(lv)} | {s_strain} | {s_det} | {sci(dt, 0)} "
                                + cell_row(c))
    return "\n".join(rows)


def poisson_table(mx, level):
    rows = ["| material | dt (s) " + CELL_HEAD, "| --- | ---: " + CELL_RULE]
    for m in mx.data["materials"]:
        if m["E"] != 1e7:
            continue
        for dt in (1e-4, 1e-3):
            for sc in TOOL_SCHEMES:
                if (sc == "expl") != (dt == 1e-4):
                    continue
                c = mx.cell(m["E"], m["nu"], dt, level, sc, m["plane"])
                if c:
                    rows.append(f"| {c.material()} | {sci(dt, 0)} " + cell_row(c))
    return "\n".join(rows)


def swing_table(mx):
    by = {(w["E"], w["level"], w["dt"], w["scheme"]): w for w in mx.data["swings"]}
    rows = ["| E (Pa) | s | dt (s) | " + " | ".join(TOOL_SCHEMES) + " |",
            "| --- | ---: | ---: |" + " ---: |" * len(TOOL_SCHEMES)]
    keys = sorted({(w["E"], w["level"], w["dt"]) for w in mx.data["swings"]})
    for E, lv, dt in keys:
        row = f"| {e_name(E)} | {num(lv)} | {sci(dt, 0)} |"
        for sc in TOOL_SCHEMES:
            w = by[(E, lv, dt, sc)]
            if not w["start_ok"]:
                row += " no static shape |"
            elif w["diverged_at"] >= 0:
                row += f" diverged @{w['diverged_at']} |"
            else:
                row += f" {sci(w['drift'])} |"
        rows.append(row)
    return "\n".join(rows)


def long_table(mx):
    rows = ["| r | Newton budget | drift (undamped) | drift over the first half | E_N/E_0 − 1 | "
            "damped: max step change / E_0 |", "| ---: | ---: | ---: | ---: | ---: | ---: |"]
    for s in mx.data["long_swings"]:
        if not s["ok"]:
            rows.append(f"| {s['r']} | {s['newton']} | diverged | | | |")
            continue
        rows.append(f"| {s['r']} | {s['newton']} | {sci(s['drift'])} | {sci(s['drift_half'])} | "
                    f"{sci(s['final_change'])} | {sci(s['damped_worst_rise'])} |")
    return "\n".join(rows)


def values(mx):
    """Every $name of the template."""
    v = {}
    setup, settings = mx.setup, mx.data["settings"]
    ref = mx.material(1e7, 0.3)
    if not ref:
        raise ClaimError("the reference material E = 1e7, ν = 0.3 is missing: run the whole "
                         "matrix, not --quick")
    main_level = 0.1
    n_stress = sum(1 for m in mx.data["materials"] if m["plane"] == "stress")
    n_strain = len(mx.data["materials"]) - n_stress
    per_material = len(setup["dts"]) * len(setup["levels"]) * len(TOOL_SCHEMES)
    v.update(
        seconds=mx.data["seconds"], rho=num(setup["rho"], 6), free_dofs=setup["free_dofs"],
        r=setup["basis_size"], youngs=", ".join(e_name(E) for E in setup["youngs"]),
        poisson=", ".join(num(x) for x in setup["poisson"]),
        dts=", ".join(num(x) for x in setup["dts"]),
        levels=", ".join(num(x) for x in setup["levels"]),
        cells_stress=n_stress * per_material, cells_strain=n_strain * per_material,
        min_steps=setup["min_steps"], max_steps=setup["max_steps"],
        divergence_factor=num(settings["divergence_factor"]),
        energy_tolerance=num(settings["energy_tolerance"]),
        retry_iterations=settings["retry_iterations"], max_substeps=settings["max_substeps"],
        max_residual_ratio=num(settings["max_residual_ratio"]),
        bound_ratio=num(setup["bound_ratio"]), silent_error=num(setup["silent_error"]),
        main_level=num(main_level), swing_steps=mx.data["swing_steps"],
        long_steps=mx.data["long_steps"], converged=mx.data["long_converged_newton"],
        long_periods=f"{mx.data['long_steps'] * 1e-3 / ref['period']:.0f}")

    table, stats = comparison(mx)
    v["comparison_table"] = table
    v["cells_per_scheme"] = stats["safe1"]["cells"]
    for sc in SCHEMES:
        for k, x in stats[sc].items():
            v[f"{sc}_{k}"] = num(x) if isinstance(x, float) else x
    for sc in IMPLICIT:
        claim(stats[sc]["silent_energy"] == 0, "a state above the check is not handed out")
    # Cell by cell: stable with one stepper and not with the other, at the same budget.
    for safe, plain in (("safe1", "plain1"), ("safe5", "plain5")):
        pairs = [(c, mx.cell(c.E, c.nu, c.dt, c.level, plain, c.plane))
                 for c in mx.cells if c.scheme == safe]
        v[f"{safe}_only_stable"] = sum(c.stable and not p.stable for c, p in pairs)
        plain_only = [c for c, p in pairs if p.stable and not c.stable]
        v[f"{plain}_only_stable"] = len(plain_only)
        if safe == "safe5":
            claim(all(c.E >= 1e9 and c.dt >= 1e-2 and c.diverged for c in plain_only),
                  "all at E ≥ 1e9 and dt ≥ 1e-2, where the checked step reports divergence")
    v["safe_silent_list"] = joined([
        f"{c.material()} dt = {sci(c.dt, 0)} s = {num(c.level)} {c.scheme} "
        f"(dt·ω1 {num(c.dt_omega1, 2)}): E/budget {num(c.max_energy_over_budget)}, "
        f"error {sci(c.error_vs_full)}"
        for c in mx.cells if c.scheme in IMPLICIT and c.silent and not c.full_inverted])
    v["safe_unstable_list"] = joined([
        f"{c.material()} dt = {sci(c.dt, 0)} s = {num(c.level)} {c.scheme} ({c.red_status()})"
        for c in mx.cells if c.scheme in IMPLICIT and not c.stable and c.full_fine])

    # Explicit: below and above its linear limit.
    below = [c for c in mx.cells if c.plane == "stress" and c.scheme == "expl"
             and c.dt < mx.material(c.E, c.nu)["dt_crit_red"]]
    above = [c for c in mx.cells if c.plane == "stress" and c.scheme == "expl"
             and c.dt >= mx.material(c.E, c.nu)["dt_crit_red"]]
    v.update(expl_below_stable=sum(c.stable for c in below), expl_below=len(below),
             expl_above_stable=sum(c.stable for c in above), expl_above=len(above))
    claim(all(c.diverged for c in above if not c.stable),
          "above it, where it diverged and said so")
    ratios = [m["dt_crit_red"] / m["dt_crit_full"] for m in mx.data["materials"]]
    v.update(limit_ratio_min=num(min(ratios), 2), limit_ratio_max=num(max(ratios), 2))

    # The safe step per load level, and where it stays stable.
    per_level, up_to = [], []
    for lv in setup["levels"]:
        parts = []
        for sc in IMPLICIT:
            cs = [c for c in mx.cells if c.plane == "stress" and c.scheme == sc and c.level == lv]
            parts.append(f"{sum(c.stable for c in cs)}/{len(cs)} ({sc})")
        per_level.append(f"s = {num(lv)}: " + ", ".join(parts))
    for sc in IMPLICIT:
        for lv in setup["levels"]:
            ok, bad = mx.stable_up_to(sc, lv)
            tail = " (all)" if math.isinf(bad) else f" (first failure at {num(bad, 2)})"
            up_to.append(f"{sc} s = {num(lv)}: {num(ok, 2)}{tail}")
    v["safe_per_level"] = "; ".join(per_level)
    v["safe_stable_up_to"] = "; ".join(up_to)
    small = [c for c in mx.cells if c.plane == "stress" and c.scheme in IMPLICIT
             and c.level <= 0.01 and not c.stable]
    v["small_load_failures"] = joined(
        [f"{c.material()} dt = {sci(c.dt, 0)} {c.scheme} ({c.red_status()})" for c in small])
    large_ok = min(mx.stable_up_to(sc, lv)[0] for sc in IMPLICIT for lv in setup["levels"]
                   if lv >= 0.1)
    v["large_ok"] = num(large_ok, 2)
    v["large_ok_steps"] = f"{2 * math.pi / large_ok:.0f}" if large_ok > 0 else "∞"

    # E only through dt·ω: (E, dt) is (k²E, dt/k).
    a = mx.cell(1e3, 0.3, 1e-2, main_level, "safe1")
    b = mx.cell(1e7, 0.3, 1e-4, main_level, "safe1")
    v.update(sim_q_a=num(a.q_ratio, 6), sim_q_b=num(b.q_ratio, 6), sim_drift_a=sci(a.drift, 3),
             sim_drift_b=sci(b.drift, 3), sim_error_a=sci(a.error_vs_full, 3),
             sim_error_b=sci(b.error_vs_full, 3),
             omega_ratio=num(ref["omega_max_red"] / (2 * math.pi * ref["f1_hz"]), 3))

    # The safe step against the full space.
    impl = [c for c in mx.cells if c.plane == "stress" and c.scheme in IMPLICIT]
    unstable = [c for c in impl if not c.stable]
    full_bad = lambda c: not c.full_ok or c.full_inverted  # noqa: E731
    v.update(impl_total=len(impl), impl_unstable=len(unstable),
             impl_unstable_full_bad=sum(full_bad(c) for c in unstable),
             impl_stable_full_bad=sum(full_bad(c) for c in impl if c.stable),
             impl_fallback_cells=sum(c.fallbacks > 0 for c in impl),
             impl_over_budget_cells=sum(c.over_budget_steps > 0 for c in impl))
    v["small_strain"] = num(max(c.full_max_strain for c in mx.cells
                                if c.level <= 0.01 and c.full_strain_meaningful))
    all_finite = all(c.finite for c in mx.cells)
    claim(all_finite, "Every state a stepper handed out in the whole matrix was finite")

    # One Newton iteration against five, safe and plain, at E = 1e7, dt = 1e-2.
    for sc in SCHEMES:
        c = mx.cell(1e7, 0.3, 1e-2, main_level, sc)
        v[f"ref_{sc}_drift"] = sci(c.drift)
        v[f"ref_{sc}_error"] = sci(c.error_vs_full)
        v[f"ref_{sc}_status"] = c.red_status()
        v[f"ref_{sc}_ob"] = c.over_budget_steps
    v["ref_dt_omega1"] = num(1e-2 * 2 * math.pi * ref["f1_hz"], 2)

    # Long swings.
    ls = {(s["r"], s["newton"]): s for s in mx.data["long_swings"]}
    k = mx.data["long_converged_newton"]
    for r in (5, 30):
        for n, tag in ((1, "one"), (k, "conv")):
            s = ls[(r, n)]
            claim(s["ok"], f"the long swing at r = {r}, budget {n} runs through")
            v[f"long_{tag}_r{r}_drift"] = sci(s["drift"])
            v[f"long_{tag}_r{r}_final"] = sci(s["final_change"])
    claim(all(s["damped_worst_rise"] < 0 for s in mx.data["long_swings"] if s["ok"]),
          "Damped runs lose energy at every step")
    claim(all(s["drift_half"] >= 0.9 * s["drift"] for s in mx.data["long_swings"]
              if s["newton"] == k), "an oscillation that does not grow")
    claim(all(0.4 * s["drift"] <= s["drift_half"] <= 0.6 * s["drift"] and s["final_change"] < 0
              for s in mx.data["long_swings"] if s["newton"] == 1),
          "leaks away steadily, about half of it over the first half of the run")

    # Where StVK breaks down: the load sweep at E = 1e7, ν = 0.3, dt = 1e-4.
    before = inverted = None
    for lv in setup["levels"]:
        c = mx.cell(1e7, 0.3, 1e-4, lv, "safe5")
        if c.full_inverted:
            inverted = c
            break
        before = c
    claim(before and inverted, "up to s = … no inversion … at s = … an element inverts")
    v.update(before_level=num(before.level), before_strain=num(before.full_max_strain),
             before_stretch=num(before.full_min_stretch), before_error=sci(before.error_vs_full),
             inv_level=num(inverted.level), inv_det=num(inverted.full_min_detF),
             inv_strain=num(inverted.full_max_strain), inv_stretch=num(inverted.full_min_stretch),
             inv_error=sci(inverted.error_vs_full))
    statics = statics_of(mx)
    static_inv = next((lv for lv in setup["levels"]
                       if statics[lv]["ok"] and statics[lv]["min_det"] <= 0), None)
    claim(static_inv is not None, "The static solution itself holds an inverted element")
    v.update(static_inv_level=num(static_inv), static_inv_det=num(statics[static_inv]["min_det"]),
             static_inv_strain=num(statics[static_inv]["max_strain"]))
    fails = next((lv for lv in setup["levels"]
                  if mx.cell(1e7, 0.3, 1e-3, lv, "safe5").full_status == "Newton fails"), None)
    claim(fails is not None, "At dt = 1e-3 the full Newton fails outright")
    v["newton_fails_level"] = num(fails)
    v["compression"] = f"{100 * (1 - 1 / math.sqrt(3)):.0f}"

    v["time_scales_table"] = time_scales(mx)
    v["map_table"] = product_map(mx)
    v["main_table"] = main_table(mx, main_level)
    v["load_sweep_table"] = load_sweep(mx)
    v["poisson_table"] = poisson_table(mx, main_level)
    v["swing_table"] = swing_table(mx)
    v["long_table"] = long_table(mx)
    return v


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cells", default=os.path.join(ROOT, "docs", "stability_cells.csv"))
    p.add_argument("--data", default=os.path.join(ROOT, "docs", "stability_data.json"))
    p.add_argument("--template", default=os.path.join(ROOT, "bench", "stability_report.md.in"))
    p.add_argument("--out", default=os.path.join(ROOT, "docs", "stability.md"))
    a = p.parse_args()
    try:
        with open(a.cells, newline="", encoding="utf-8") as f:
            cells = [Cell(row) for row in csv.DictReader(f)]
        with open(a.data, encoding="utf-8") as f:
            data = json.load(f)
        with open(a.template, encoding="utf-8") as f:
            template = string.Template(f.read())
        filled = values(Matrix(cells, data))
    except (OSError, KeyError, ValueError, ClaimError) as e:
        sys.exit(f"stability_report.py: {e}")
    try:
        text = template.substitute(filled)
    except KeyError as e:
        sys.exit(f"stability_report.py: {a.template} names ${e.args[0]}, which this script does "
                 "not fill: add it to values() or fix the name")
    except ValueError as e:
        sys.exit(f"stability_report.py: {a.template}: {e} (write $$ for a dollar sign)")
    with open(a.out, "w", encoding="utf-8") as f:
        f.write(text)
    print(f"stability_report.py: wrote {a.out} from {len(cells)} cells", file=sys.stderr)


if __name__ == "__main__":
    main()
