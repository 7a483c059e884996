#!/usr/bin/env python3
"""Prints the main numbers of a study's analysis.json as markdown tables, so that a
write-up quotes only what the checked-in data give: the run checks, the transition per R,
the exponents, the critical point across sizes with the percolation twin's bias, the
refinement and where E_0 went (from fig18_energy_stack.csv beside analysis.json, when it is
there). An estimate that is not a measurement is printed as "not measured (why)", never as a
number. Usage:
    python3 scripts/study_summary.py docs/results/sizes/data/analysis.json"""
import csv
import json
import math
import sys
from pathlib import Path


# The physical range of each kind of estimate (include/fragsim/base/measurement.hpp): lower and upper bound.
RANGES = {"eta_c": (0.0, None), "exponent": (0.0, None), "moment": (0.0, None), "tau": (1.0, 3.0), "any": (None, None)}


def _g(x):
    return f"{x:.3g}"


def not_measured(v, q, value, error):
    """Why an estimate that analysis.json gives without a reason (a file written before the rule, or a
    measurement read again) is not a measurement of kind q; None when it is. The rule of
    include/fragsim/base/measurement.hpp, as its read_measurement applies it to what it reads."""
    w = v.get("window")
    if isinstance(w, list) and len(w) == 2 and all(isinstance(b, (int, float)) for b in w):
        if w[0] > w[1]:
            return f"its fit window is inverted: the lower edge {_g(w[0])} lies above the upper edge {_g(w[1])}"
        if w[0] == w[1]:
            return f"its fit window {_g(w[0])} ... {_g(w[1])} is empty"
    n = v.get("n")
    if isinstance(n, (int, float)) and n < 3:
        return ("no point lies in its fit window; a fit needs 3" if n == 0
                else f"its fit has {n:g} point{'' if n == 1 else 's'}, fewer than the 3 it needs")
    x = v.get(value)
    if not isinstance(x, (int, float)) or not math.isfinite(x):
        return "no estimate could be made"
    if v.get("at_grid_edge") is True:
        return "the largest value lies at the edge of the grid, so the maximum is not bracketed"
    lo, hi = RANGES[q]
    if lo is not None and x <= lo + 1e-9 * max(1.0, abs(lo)):
        return f"{_g(x)} is outside its physical range" + (f" {_g(lo)} < x < {_g(hi)}" if hi else " x > 0")
    if hi is not None and x >= hi - 1e-9 * max(1.0, abs(hi)):
        return f"{_g(x)} is outside its physical range {_g(lo)} < x < {_g(hi)}"
    e = usable_error(x, v.get(error))
    if e is not None and e >= abs(x):
        return f"its error {_g(e)} is not smaller than the magnitude of its value {_g(x)}, so it is consistent with zero"
    return None


def usable_error(x, e):
    """An error that vanishes to round-off (at most 1e-9 of the value) is no error."""
    if not isinstance(e, (int, float)) or not math.isfinite(e) or e < 0 or e <= 1e-9 * abs(x):
        return None
    return e


def pm(v, q=None, digits=3, value="value", error="error"):
    """An estimate of analysis.json: "v ± e", or "not measured (why)" when the analysis says so (value
    null with a reason: include/fragsim/base/measurement.hpp) or, for a kind q of estimate
    ("eta_c", "exponent", "tau", "moment", "any"), when the rule finds it; "n/a" when it is absent.
    Without q (a mean, a bias) the value is shown as it is."""
    if isinstance(v, list):  # [value, error], as scaling rows were written before the reasons
        v = {"value": v[0] if v else None, "error": v[1] if len(v) > 1 else None}
    if isinstance(v, dict) and v.get("reason"):
        return f"not measured ({v['reason']})"
    if not isinstance(v, dict) or v.get(value) is None:
        return "n/a"
    if q is not None:
        why = not_measured(v, q, value, error)
        if why:
            return f"not measured ({why})"
    e = usable_error(v[value], v.get(error))
    return f"{v[value]:.{digits}g} ± {e:.2g}" if e is not None else f"{v[value]:.{digits}g}"


def num(x, digits=3):
    return "n/a" if x is None else f"{x:.{digits}g}"


def run_checks(a):
    """The grid per R (points, events per point), the capped events and the largest ledger error."""
    points = a.get("grid_points") or []
    if not points:
        return
    print("Run checks:\n")
    for R in sorted({p["R"] for p in points}):
        at = [p for p in points if p["R"] == R]
        n = [p["events"] for p in at if p.get("events") is not None]
        capped = sum(p.get("capped") or 0 for p in at)
        etas = sorted(p["eta"] for p in at if p.get("eta") is not None)
        print(f"- R = {R:g} cm: {len(at)} grid points, eta {etas[0]:g} … {etas[-1]:g}, "
              f"{min(n)} … {max(n)} events per point ({sum(n)} in all), {capped} capped")
    worst = max((p for p in points if p.get("max_rel_error") is not None), key=lambda p: p["max_rel_error"],
                default=None)
    if worst:
        print(f"- largest ledger error: {worst['max_rel_error']:.2g} of E_0 (R = {worst['R']:g} cm, "
              f"eta = {worst['eta']:g})")
    print(f"- capped calibration events: {a.get('capped_calibration_events', 'n/a')}\n")


a = json.load(open(sys.argv[1]))
print(f"Study `{a['study']}`, code {a['code_version']}: {a['events']} events "
      f"({a['grid_events']} on the grid), {a['cpu_seconds'] / 3600:.2f} CPU hours; "
      f"{a.get('capped_events', 'n/a')} capped grid events.\n")
run_checks(a)
print(f"- E_s = {a['E_s_calibration']:.4g} erg (calibration at eta = {a['calibration_eta']}); "
      f"pooled energy per break of the grid {num(a.get('E_s_pooled'), 4)} erg "
      f"({100 * (a.get('E_s_pooled_relative_change') or 0):+.1f} %).")
for t in a["threshold"]:
    print(f"- R = {t['R']:g} cm: E_d = {t['E_d']:.3g} ± {t['E_d_error'] or 0:.2g} erg, "
          f"eta_0 = {num(t['eta_0'])} ± {num(t['eta_0_error'], 2)} ({t['n']} seeds)")
print("\n| R (cm) | eta_c (max <eps_R>) | eta_c (max <M2/M1>) | max <eps_R> | <M2/M1> peak (g) | "
      "peak FWHM | <M_max/M_tot> at eta_c | tau | tau window (g) |")
print("|---|---|---|---|---|---|---|---|---|")
for r in a["eta_c_by_R"]:
    tau = r.get("tau")
    win = (f"{tau['window'][0]:.3g} … {tau['window'][1]:.3g}"
           if tau and tau.get("value") is not None and tau.get("window") else "n/a")
    print(f"| {r['R']:g} | {pm(r['eta_c_epsR'], 'eta_c')} | {pm(r['eta_c_M2M1'], 'eta_c')} | {num(r['epsR_max'])} | "
          f"{num(r['M2M1_peak_height'])} | {num(r['M2M1_peak_width'])} | {pm(r['order_at_eta_c'])} | "
          f"{pm(tau, 'tau') if tau else 'n/a'} | {win} |")
print("\nExtrapolation of eta_c (weighted least squares, intercept a of a + b x):\n")
for est, forms in (a.get("eta_c_extrapolation") or {}).items():
    for form, fit in forms.items():
        if fit and fit.get("reason"):
            print(f"- {est}, x = {form}: eta_c(inf) not measured ({fit['reason']})")
        elif fit:
            print(f"- {est}, x = {form}: eta_c(inf) = {fit['intercept']:.3g} ± {num(fit['intercept_error'], 2)} "
                  f"(slope {fit['slope']:.3g} ± {num(fit['slope_error'], 2)}, {fit['n']} radii)")
ps = a.get("M2M1_peak_scaling") or {}
for k, fit in ps.items():
    if fit and fit.get("reason"):
        print(f"- {k}: exponent not measured ({fit['reason']})")
    elif fit:
        print(f"- {k}: exponent {fit['slope']:.3g} ± {num(fit['slope_error'], 2)} ({fit['n']} radii)")
print(f"\nExponents at the largest R: beta = {pm(a.get('beta'), 'exponent')}, gamma = {pm(a.get('gamma'), 'exponent')}, "
      f"tau = {pm(a.get('tau'), 'tau')} (at eta = {num(a.get('tau_eta'))}).")
for k in ("3", "5"):
    m = (a.get("moments") or {}).get(k)
    if m:
        pred = m.get("prediction")
        pred = (pm(pred, 'moment') if isinstance(pred, dict)
                else pm({"value": pred, "error": m.get("prediction_error")}, 'moment'))
        print(f"- mu_{k}/mu_2 = {pm(m, 'moment', value='slope')} from {m['n']} events "
              f"(threshold M2/M1 >= {num(m.get('threshold'))} g); gap scaling with the fitted tau: {pred}")
print("\ntau against its window (largest R):\n\n| lower (polygons) | upper (x m_xi) | tau | bins |\n|---|---|---|---|")
for w in a.get("tau_windows", []):
    value = "value" if "value" in w else "tau"  # "tau" before the reasons
    print(f"| {w['lo_polygons']:g} | {w['hi_cutoff']:g} | {pm(w, 'tau', value=value)} | {w['n']} |")
print("\nMoment slopes against the threshold (largest R):\n\n| fraction | threshold (g) | mu3/mu2 | mu5/mu2 | events |"
      "\n|---|---|---|---|---|")
for t in a.get("moment_thresholds", []):
    print(f"| {t['fraction']:g} | {num(t['threshold'])} | {pm(t['mu3_mu2'], 'moment')} | {pm(t['mu5_mu2'], 'moment')} | {t['n']} |")
print("\nScaling relations:\n\n| from | derived | value | measured deviation (sigma) |\n|---|---|---|---|")
for r in a.get("scaling", []):
    d = r["derived"]
    print(f"| {r['from']} | {d} | {pm(r[d], 'tau' if d == 'tau' else 'any' if d == 'alpha' else 'exponent')} | {num(r['deviation'], 2)} |")
variants = a.get("variants", [])
if len(variants) > 1:
    print("\nVariants (largest R):\n")
    print("| variant | events | E_s (erg) | eta_0 | eta_c (eps_R) | eta_c (M2/M1) | max <eps_R> | "
          "<M_max/M_tot> at eta_c | at eta 1.5 | tau | jet share at eta 1 | bending | compression | capped |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for v in variants:
        def share(k):
            return "n/a" if v.get(k) is None else f"{100 * v[k]:.1f} %"
        print(f"| {v['name']} | {v['events']} | {num(v.get('E_s'), 4)} | {pm(v.get('eta_0'), 'eta_c')} | "
              f"{pm(v.get('eta_c_epsR'), 'eta_c')} | {pm(v.get('eta_c_M2M1'), 'eta_c')} | {num(v.get('epsR_max'))} | "
              f"{pm(v.get('order_at_eta_c'))} | {pm(v.get('order_at_1.5'))} | {pm(v.get('tau'), 'tau')} | "
              f"{pm(v.get('jet_fraction_at_1'))} | {share('bending_share')} | {share('compression_share')} | "
              f"{v.get('capped', 'n/a')} |")


def refinement(a):
    """[study.refine] and the points each round added, with the estimates it started from."""
    ref = a.get("refinement")
    if not ref:
        return
    print(f"\nRefinement: spacing {ref['spacing']:g}, half_width {ref['half_width']:g}, {ref['n_events']} events "
          f"per added point, up to {ref['rounds']} rounds of at most {ref['max_points']} points.\n")
    if not ref.get("planned"):
        print("- no round planned yet: the coarse grid is not complete")
        return
    print("| R (cm) | round | eta_c (eps_R) | eta_c (M2/M1) | window | points added (events stored / planned) |")
    print("|---|---|---|---|---|---|")
    for r in ref["planned"]:
        w = r.get("window") or [None, None]
        win = "none" if w[0] is None else f"{w[0]:.3g} … {w[1]:.3g}"
        pts = ", ".join(f"{p['eta']:g} ({p['events_stored']}/{p['n_events']})" for p in r.get("points", [])) or "none"
        name = f"{r['variant_name']}, " if r.get("variant") else ""
        print(f"| {name}{r['R']:g} | {r['round']} | {pm(r['eta_c_epsR'])} | {pm(r['eta_c_M2M1'])} | {win} | {pts} |")


def spread(rows):
    """The range of the measured values of tau over its windows: how it moves with the window's edges."""
    v = [r["value"] for r in rows if isinstance(r, dict) and r.get("value") is not None
         and not not_measured(r, "tau", "value", "error")]
    return f"{min(v):.3g} … {max(v):.3g} over {len(v)} of {len(rows)} windows" if v else "none measured"


TWIN_KIND = {"x_c": "eta_c", "tau": "tau", "beta": "exponent", "gamma": "exponent", "mu3_mu2": "moment",
             "mu5_mu2": "moment"}


def critical(a):
    """The critical point across sizes: the collapse against the twin's and the exact one, eta_c(R -> inf),
    tau pooled near eta_c with its window sensitivity, beta and gamma with eta_c moved, the twin's bias."""
    c = a.get("critical")
    if not c:
        return
    col, twin_col = c.get("collapse") or {}, c.get("twin_collapse")
    exact = (twin_col or {}).get("exact") or {}
    print(f"\nThe critical point across sizes (spacing {c['spacing']:g}):\n")
    print("| collapse | fragmentation | percolation twin | exact |\n|---|---|---|---|")
    for k, label, kind in (("gamma_over_nu", "gamma/nu", "exponent"), ("inv_nu", "1/nu", "exponent"),
                          ("eta_c", "eta_c (twin: x_c)", "eta_c")):
        tw = pm(twin_col.get(k), kind) if twin_col else "no twin collapse"
        ex = num(exact.get("x_c" if k == "eta_c" else k), 4) if exact else "n/a"
        print(f"| {label} | {pm(col.get(k), kind)} | {tw} | {ex} |")
    def quality(c):
        if not c:
            return "no twin collapse"
        return "not measured" if c.get("quality_S") is None else f"{c['quality_S']:.3g} ({c.get('points')} points)"
    print(f"| quality S | {quality(col)} | {quality(twin_col)} | |")
    print(f"\n- eta_c(R -> inf) from the collapse's 1/nu: {pm(c.get('eta_c_inf'), 'eta_c')}")
    print("\n| R (cm) | eta_c | tau pooled (half width: tau, events; its range over the window edges) | "
          "beta at eta_c - err, eta_c, + err | gamma at eta_c - err, eta_c, + err |\n|---|---|---|---|---|")
    for r in c.get("by_R", []):
        taus = "<br>".join(f"±{t['half_width']:g}: {pm(t['tau'], 'tau')}, events {t['events']}; "
                           f"{spread([w['tau'] for w in t.get('window_scan', [])])}" for t in r.get("tau_pooled", []))
        three = lambda e: " / ".join(pm(e.get(k), 'exponent') for k in ("eta_c_minus", "eta_c", "eta_c_plus"))
        print(f"| {r['R']:g} | {pm(r['eta_c'], 'eta_c')} | {taus or 'none'} | {three(r['beta'])} | {three(r['gamma'])} |")
    print("\nThe percolation twin (bias = twin - exact; an exponent of the discs is compared with anything only "
          "together with its bias):\n")
    print("| R (cm) | lattice | quantity | twin | exact | bias |\n|---|---|---|---|---|---|")
    for t in c.get("twin", []):
        if t.get("reason"):
            print(f"| {t['R']:g} | | | {t['reason']} | | |")
            continue
        for k in ("x_c", "tau", "beta", "gamma", "mu3_mu2", "mu5_mu2"):
            print(f"| {t['R']:g} | {t['L']} x {t['L']} | {k} | {pm(t.get(k), TWIN_KIND[k])} | {num(t['exact'][k], 4)} | "
                  f"{pm(t['bias'][k])} |")


def energy(path):
    """Where E_0 went at every grid point (fractions of E_0), from data/fig18_energy_stack.csv."""
    if not path.is_file():
        return
    rows = list(csv.DictReader(open(path)))
    if not rows:
        return
    print("\nWhere E_0 went (fractions of E_0; breaking E_R, rigid motion of the fragments, dissipated, left "
          "stored):\n\n| R (cm) | eta | E_R | K_rigid | E_diss | left | ledger error |\n|---|---|---|---|---|---|---|")
    for r in rows:
        f = {k: float(v) for k, v in r.items()}
        print(f"| {f['R']:g} | {f['eta']:g} | {f['E_R']:.3f} | {f['K_rigid']:.3f} | {f['E_diss']:.3f} | "
              f"{f['left']:.3f} | {f['ledger_error']:.1g} |")


refinement(a)
critical(a)
energy(Path(sys.argv[1]).with_name("fig18_energy_stack.csv"))
