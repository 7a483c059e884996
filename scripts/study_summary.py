#!/usr/bin/env python3
"""Prints the main numbers of a study's analysis.json as markdown tables, so that a
write-up quotes only what the checked-in data give. Usage:
    python3 scripts/study_summary.py docs/results/sizes/data/analysis.json"""
import json
import sys


def pm(v, digits=3, value="value", error="error"):
    """An estimate of analysis.json: "v ± e", "not measured (why)" when the analysis says so
    (value null with a reason: include/fragsim/base/measurement.hpp), "n/a" when it is absent."""
    if isinstance(v, list):  # [value, error], as scaling rows were written before the reasons
        v = {"value": v[0] if v else None, "error": v[1] if len(v) > 1 else None}
    if isinstance(v, dict) and v.get("reason"):
        return f"not measured ({v['reason']})"
    if not isinstance(v, dict) or v.get(value) is None:
        return "n/a"
    e = v.get(error)
    return f"{v[value]:.{digits}g} ± {e:.2g}" if e is not None else f"{v[value]:.{digits}g}"


def num(x, digits=3):
    return "n/a" if x is None else f"{x:.{digits}g}"


a = json.load(open(sys.argv[1]))
print(f"Study `{a['study']}`, code {a['code_version']}: {a['events']} events "
      f"({a['grid_events']} on the grid), {a['cpu_seconds'] / 3600:.2f} CPU hours; "
      f"{a.get('capped_events', 'n/a')} capped grid events.\n")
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
    print(f"| {r['R']:g} | {pm(r['eta_c_epsR'])} | {pm(r['eta_c_M2M1'])} | {num(r['epsR_max'])} | "
          f"{num(r['M2M1_peak_height'])} | {num(r['M2M1_peak_width'])} | {pm(r['order_at_eta_c'])} | "
          f"{pm(tau) if tau else 'n/a'} | {win} |")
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
print(f"\nExponents at the largest R: beta = {pm(a.get('beta'))}, gamma = {pm(a.get('gamma'))}, "
      f"tau = {pm(a.get('tau'))} (at eta = {num(a.get('tau_eta'))}).")
for k in ("3", "5"):
    m = (a.get("moments") or {}).get(k)
    if m:
        pred = m.get("prediction")
        pred = pm(pred) if isinstance(pred, dict) else pm({"value": pred, "error": m.get("prediction_error")})
        print(f"- mu_{k}/mu_2 = {pm(m, value='slope')} from {m['n']} events "
              f"(threshold M2/M1 >= {num(m.get('threshold'))} g); gap scaling with the fitted tau: {pred}")
print("\ntau against its window (largest R):\n\n| lower (polygons) | upper (x m_xi) | tau | bins |\n|---|---|---|---|")
for w in a.get("tau_windows", []):
    value = "value" if "value" in w else "tau"  # "tau" before the reasons
    print(f"| {w['lo_polygons']:g} | {w['hi_cutoff']:g} | {pm(w, value=value)} | {w['n']} |")
print("\nMoment slopes against the threshold (largest R):\n\n| fraction | threshold (g) | mu3/mu2 | mu5/mu2 | events |"
      "\n|---|---|---|---|---|")
for t in a.get("moment_thresholds", []):
    print(f"| {t['fraction']:g} | {num(t['threshold'])} | {pm(t['mu3_mu2'])} | {pm(t['mu5_mu2'])} | {t['n']} |")
print("\nScaling relations:\n\n| from | derived | value | measured deviation (sigma) |\n|---|---|---|---|")
for r in a.get("scaling", []):
    d = r["derived"]
    print(f"| {r['from']} | {d} | {pm(r[d])} | {num(r['deviation'], 2)} |")
variants = a.get("variants", [])
if len(variants) > 1:
    print("\nVariants (largest R):\n")
    print("| variant | events | E_s (erg) | eta_0 | eta_c (eps_R) | eta_c (M2/M1) | max <eps_R> | "
          "<M_max/M_tot> at eta_c | at eta 1.5 | tau | jet share at eta 1 | bending | compression | capped |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for v in variants:
        def share(k):
            return "n/a" if v.get(k) is None else f"{100 * v[k]:.1f} %"
        print(f"| {v['name']} | {v['events']} | {num(v.get('E_s'), 4)} | {pm(v.get('eta_0'))} | "
              f"{pm(v.get('eta_c_epsR'))} | {pm(v.get('eta_c_M2M1'))} | {num(v.get('epsR_max'))} | "
              f"{pm(v.get('order_at_eta_c'))} | {pm(v.get('order_at_1.5'))} | {pm(v.get('tau'))} | "
              f"{pm(v.get('jet_fraction_at_1'))} | {share('bending_share')} | {share('compression_share')} | "
              f"{v.get('capped', 'n/a')} |")
