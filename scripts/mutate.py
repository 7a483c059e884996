#!/usr/bin/env python3
"""Mutation testing of fragsim: how many plausible bugs does the test suite catch?

Each mutant below is one small, plausible bug: an exact piece of source text and what it
becomes. The script applies one mutant at a time, rebuilds, and runs the tests:

  1. the mutant's focus tests (a gtest filter naming the tests most likely to catch it)
     and the golden tests, to kill it fast;
  2. if they all pass, the whole suite (ctest, stopping at the first failure).

A mutant is killed when a test fails, times out, or crashes; it survives when the whole
suite passes. A mutant whose source text is no longer found exactly once is reported as
stale (the list must follow the code), and one that does not compile as invalid. The
source is restored after every mutant, also on Ctrl-C; if the script is killed outright,
the next start restores the file from build/.../mutate-pending.json first.

  scripts/mutate.py                 # the full pass (docs/TESTING.md has the last one)
  scripts/mutate.py --smoke         # 3 mutants, the CI check that the script works
  scripts/mutate.py --only beam-ka-L0,mass-h
  scripts/mutate.py --list          # the list, and a check that each text is found once

The build tree defaults to build/mutate (configured like the release preset); pass
--build-dir build/release to reuse an existing tree. Exit status: 0 when every mutant run
was killed, 1 when one survived or was stale or invalid, 2 on bad arguments.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Mutant:
    id: str
    file: str  # relative to the repository root
    old: str  # exact text, found exactly once in the file
    new: str
    what: str  # the bug, in words
    focus: str  # gtest filter run first


MUTANTS: list[Mutant] = [
    # --- polygons and beams (MODEL.md sections 1 and 2) ---
    Mutant("mass-h", "src/dynamics/world.cpp",
           "const double m = mat.rho * mat.h * c.area;", "const double m = mat.rho * c.area;",
           "polygon mass without the thickness h", "*Beam*:*Scene*:*NonUnit*:*Mass*"),
    Mutant("inertia-rho", "src/dynamics/world.cpp",
           "const double J = mat.rho * mat.h * c.inertia;", "const double J = mat.h * c.inertia;",
           "moment of inertia without the density rho", "*NonUnit*:*Inertia*:*Conservation*"),
    Mutant("polygon-inertia-centroid", "src/geometry/polygon.cpp",
           "m.inertia = (sxx + syy) / 12.0 - m.area * dot(c_local, c_local);",
           "m.inertia = (sxx + syy) / 12.0;",
           "moment of inertia about the first vertex, not the centroid", "PolygonMass.*"),
    Mutant("beam-S-h", "src/dynamics/beam.hpp",
           "const double S = w * h;", "const double S = w;",
           "beam cross-section without the thickness", "*Beam*:*NonUnit*"),
    Mutant("beam-I-h", "src/dynamics/beam.hpp",
           "const double I = h * w * w * w / 12.0;", "const double I = w * w * w / 12.0;",
           "second moment of area without the thickness", "*Beam*:*NonUnit*"),
    Mutant("beam-ka-L0", "src/dynamics/beam.hpp",
           "c.k_a = Y_b * S / L0;", "c.k_a = Y_b * S;",
           "axial stiffness without /L0", "*Beam*:*NonUnit*"),
    Mutant("beam-timoshenko", "src/dynamics/beam.hpp",
           "c.k_s = 6.0 * Y_b * I / (L0 * (1.0 + Phi));", "c.k_s = 6.0 * Y_b * I / L0;",
           "the Timoshenko shear correction forgotten", "BeamLaw.*"),
    Mutant("beam-eps-L", "src/dynamics/beam.hpp",
           "r.eps = stretch / c.L0;", "r.eps = stretch / r.L;",
           "strain over the current length L instead of L0", "BeamLaw.*:BreakRule.*:Breaking.*"),
    Mutant("beam-torque-sign", "src/dynamics/beam.hpp",
           "r.T_i = -M_i;", "r.T_i = M_i;",
           "sign of the torque on i flipped", "BeamLaw.*"),
    Mutant("beam-shear-sign", "src/dynamics/beam.hpp",
           "r.fx_i = N * ex + V * ey;", "r.fx_i = N * ex - V * ey;",
           "sign of the shear force flipped in x", "BeamLaw.*"),
    Mutant("beam-L0-rest", "src/dynamics/world.cpp",
           "const double L0 = std::sqrt(dx * dx + dy * dy);", "const double L0 = e.w;",
           "rest length taken as the edge width, not |c_j - c_i|", "*Beam*:*NonUnit*:*Voronoi*:*Body*"),
    # --- breaking (MODEL.md section 3) ---
    Mutant("break-strict", "src/dynamics/world.cpp",
           "o.breaks[b] = rule.load(e.eps, e.theta_i, e.theta_j) >= 1.0 && breakable[body[i]] != 0;",
           "o.breaks[b] = rule.load(e.eps, e.theta_i, e.theta_j) > 1.0 && breakable[body[i]] != 0;",
           "a beam breaks at p > 1 instead of p >= 1", "Break*.*"),
    Mutant("break-compression", "src/fracture/breaking.hpp",
           "const double ep = compression ? std::fabs(eps) : std::max(eps, 0.0);",
           "const double ep = std::fabs(eps);",
           "compression always counts", "BreakRule.*:Breaking.*"),
    Mutant("break-bend-one-end", "src/fracture/breaking.hpp",
           "return std::max(std::fabs(theta_i), std::fabs(theta_j)) * inv_t_theta;",
           "return std::fabs(theta_i) * inv_t_theta;",
           "only the rotation at end i enters the bending term", "BreakRule.*:Breaking.*"),
    Mutant("break-energy-half", "src/dynamics/world.cpp",
           "E_R += e.U;", "E_R += 0.5 * e.U;",
           "half of a broken beam's energy goes to E_R", "Break*.*:Collision.*"),
    # --- contacts (MODEL.md section 4) ---
    Mutant("contact-Lc-one", "src/dynamics/world.cpp",
           "const double inv_Lc = 0.5 * (P.inv_r[i] + P.inv_r[j]);", "const double inv_Lc = P.inv_r[i];",
           "contact length of polygon i only, not (1/r_i + 1/r_j)/2", "*Contact*:*Lc*"),
    Mutant("contact-energy-factor", "src/dynamics/overlap.cpp",
           "f.energy = 0.5 * dU * ov.area;", "f.energy = dU * ov.area;",
           "contact energy without the 1/2", "*Contact*:Conservation.*"),
    Mutant("contact-torque-i", "src/dynamics/overlap.cpp",
           "f.tq_i = dU * (ov.gq + dx * ov.gy - dy * ov.gx);", "f.tq_i = dU * ov.gq;",
           "torque on i without the moment of the force about c_i", "*Contact*:Conservation.*"),
    Mutant("contact-torque-j-sign", "src/dynamics/world.cpp",
           "o.T_j[p] = f.tq_j;",
           "o.T_j[p] = -f.tq_j;",
           "sign of the contact torque on j flipped", "*Contact*:Conservation.*:Collision.*"),
    Mutant("contact-l-neighbours", "src/dynamics/world.cpp",
           "nb_inv_l_.push_back(1.0 / std::max(w, 0.25 * contact.l_0));",
           "nb_inv_l_.push_back(1.0 / contact.l_0);",
           "neighbours use the mean edge length l_0, not their own edge", "*Contact*"),
    Mutant("friction-bound", "src/dynamics/world.cpp",
           "std::clamp(-c_visc * vt, -contact.mu * fn_total, contact.mu * fn_total)",
           "std::clamp(-c_visc * vt, -2.0 * contact.mu * fn_total, 2.0 * contact.mu * fn_total)",
           "friction bounded by 2 mu F_n instead of mu F_n", "*Friction*:Dissipation.*"),
    Mutant("friction-not-in-ledger", "src/dynamics/world.cpp",
           "P_diss = -(fd * vn + ft * vt);", "P_diss = -(fd * vn);",
           "the work of friction missing from the ledger", "Dissipation.*:*Friction*"),
    # --- integration, energy, time step (MODEL.md section 5) ---
    Mutant("kick-full", "src/dynamics/world.cpp",
           "P.w[k] += h * P.tq[k] * P.inv_J[k];\n  }\n  if (!walls.empty()) wall_impulse = wall_impulse - h * wall_force_;\n  drop_released_forces();",
           "P.w[k] += dt * P.tq[k] * P.inv_J[k];\n  }\n  if (!walls.empty()) wall_impulse = wall_impulse - h * wall_force_;\n  drop_released_forces();",
           "a full kick of the angular velocity in the closing half-kick", "Conservation.*"),
    Mutant("kinetic-no-rotation", "src/dynamics/world.cpp",
           "K += 0.5 * (P.m[k] * (P.vx[k] * P.vx[k] + P.vy[k] * P.vy[k]) + P.J[k] * P.w[k] * P.w[k]);",
           "K += 0.5 * (P.m[k] * (P.vx[k] * P.vx[k] + P.vy[k] * P.vy[k]));",
           "kinetic energy without the rotation", "Conservation.*"),
    Mutant("dt-no-rotation", "src/dynamics/world.cpp",
           "dt_estimate_ = std::min(dt_estimate_, std::sqrt(P.J[k] / k_rot[k]));", ";",
           "time-step estimate ignores the rotational stiffness", "Stability.*:*Dt*"),
    Mutant("dt-contact-w", "src/dynamics/world.cpp",
           "const double kc = contact.yh * w * P.inv_r[k];", "const double kc = contact.yh * P.inv_r[k];",
           "contact stiffness in the time step without the edge length", "Stability.*:*Dt*"),
    Mutant("skin-lax", "src/dynamics/world.cpp",
           "const double limit2 = 0.25 * skin_ * skin_;", "const double limit2 = skin_ * skin_;",
           "near-pair list rebuilt only after a move of a whole skin, not half", "NearPairList.*:*Broad*:*Contact*"),
    # --- relaxation and the end of a run (MODEL.md sections 6 and 7) ---
    Mutant("relax-L-no-spin", "src/dynamics/world.cpp",
           "g_L_[g] += P.m[k] * (rx * uy - ry * ux) + P.J[k] * P.w[k];",
           "g_L_[g] += P.m[k] * (rx * uy - ry * ux);",
           "relaxation forgets the polygons' own spin in L", "Relaxation.*"),
    Mutant("quiet-ignores-breaks", "src/run/simulation.cpp",
           "w.time - std::max(last_break, r.first_contact) >= t_quiet_",
           "w.time - r.first_contact >= t_quiet_",
           "quiet counted from the first contact, not from the last break", "Collision.*:Relaxation.*"),
    Mutant("wave-time-min", "src/setup/collision.cpp",
           "            2.0 * std::max(RA, RB)};", "            2.0 * std::min(RA, RB)};",
           "wave crossing time of the smaller disc", "Collision.*:Relaxation.*"),
    # --- set-ups (docs/EXPERIMENTS.md) ---
    Mutant("wall-impulse-half", "src/dynamics/world.cpp",
           "  if (!walls.empty()) wall_impulse = wall_impulse - h * wall_force_;\n  drop_released_forces();",
           "  drop_released_forces();",
           "the wall's impulse of the closing half-kick is lost", "Wall*:AllSetups*"),
    Mutant("wall-no-wait", "src/run/simulation.cpp",
           "const bool quiet_1 = quiet && w.time - last_wall_touch >= t_quiet_;", "const bool quiet_1 = quiet;",
           "the collision phase ends while the disc still presses the wall", "AllSetups*"),
    Mutant("explosion-keeps-momentum", "src/setup/explosion.cpp",
           "      P.vx[k] -= ux;", "      P.vx[k] -= 0.5 * ux;",
           "the charge's mean velocity is not taken out", "AllSetups*:Setup.*"),
    # --- bodies (MODEL.md section 1) ---
    Mutant("cut-by-site", "src/geometry/body.cpp",
           "if (!keep(t.cells[k].centroid)) continue;", "if (!keep(t.cells[k].site)) continue;",
           "cells kept by their Voronoi site, not their centroid", "Cut.*:Body.*"),
    Mutant("cut-short-edges", "src/geometry/body.cpp",
           "if (e.w < w_min) {", "if (e.w <= 0.0) {",
           "no beam is dropped for a point contact", "Cut.*:Body.*"),
    # --- fragments (MODEL.md section 8) ---
    Mutant("union-skip-first", "src/analysis/fragments.cpp",
           "for (std::size_t e = 0; e < ei.size(); ++e) uf.unite(ei[e], ej[e]);",
           "for (std::size_t e = 1; e < ei.size(); ++e) uf.unite(ei[e], ej[e]);",
           "the first beam is left out of the fragments", "UnionFind.*:Fragments.*"),
    Mutant("fragment-com-unweighted", "src/analysis/fragments.cpp",
           "g.cx += m * P.x[k];", "g.cx += P.x[k];",
           "fragment centre of mass not weighted by mass", "Fragments.*:*Fragment*"),
    Mutant("fragment-K-no-spin", "src/analysis/fragments.cpp",
           "g.kinetic += 0.5 * (m * (P.vx[k] * P.vx[k] + P.vy[k] * P.vy[k]) + P.J[k] * P.w[k] * P.w[k]);",
           "g.kinetic += 0.5 * (m * (P.vx[k] * P.vx[k] + P.vy[k] * P.vy[k]));",
           "fragment kinetic energy without the polygons' spin", "Fragments.*:*Fragment*:Analyze.*"),
    # --- analysis (STUDY.md sections 2 to 4) ---
    Mutant("moments-one-body", "src/analysis/stats.cpp",
           "      skip[i] = 1;\n      ++out.excluded;",
           "      skip[i] = body == 0;\n      out.excluded += body == 0;",
           "moments exclude only body A's largest fragment", "AnalysisEvent.*"),
    Mutant("order-one-largest", "src/analysis/stats.cpp",
           "for (const auto& [body, i] : largest_of_each_body(e.fragments)) s.M_max += e.fragments[i].mass;",
           "for (const auto& [body, i] : largest_of_each_body(e.fragments)) s.M_max = std::max(s.M_max, e.fragments[i].mass);",
           "M_max is the single largest fragment, not one per body", "AnalysisEvent.*:Analysis*"),
    Mutant("hist-no-width", "src/analysis/stats.cpp",
           "h.F.push_back(w > 0.0 ? static_cast<double>(h.count[i]) / w / total : kNaN);",
           "h.F.push_back(w > 0.0 ? static_cast<double>(h.count[i]) / total : kNaN);",
           "F(m) not divided by the bin width", "AnalysisHistogram.*"),
    Mutant("hist-edge-off-by-one", "src/analysis/stats.cpp",
           "return m0 * std::pow(10.0, static_cast<double>(i) / bins_per_decade);",
           "return m0 * std::pow(10.0, static_cast<double>(i + 1) / bins_per_decade);",
           "log-bin edges shifted by one bin", "AnalysisHistogram.*"),
    Mutant("se-biased", "src/analysis/stats.cpp",
           "m.se = std::sqrt(ss / (n - 1.0) / n);", "m.se = std::sqrt(ss / n / n);",
           "standard error with 1/n instead of 1/(n - 1)", "AnalysisMean.*"),
    Mutant("fit-se-dof", "src/analysis/stats.cpp",
           "const double s2 = rss / (nn - 2.0);", "const double s2 = rss / nn;",
           "slope error of a line fit with n instead of n - 2 degrees of freedom", "AnalysisFit.*"),
    # --- the study (STUDY.md section 1) ---
    Mutant("calibration-phase1-ER", "src/study/event.hpp",
           "    ER += e.E_R;\n    NB += e.broken;",
           "    ER += e.phase1_E_R;\n    NB += e.broken;",
           "the calibration takes E_R of phase 1 only", "Calibration.*:Study.Calib*"),
    Mutant("speed-no-2", "src/study/runner.cpp",
           "return eta * std::sqrt(2.0 * static_cast<double>(N_c) * E_s / M);",
           "return eta * std::sqrt(static_cast<double>(N_c) * E_s / M);",
           "v0 from eta without the factor 2 of E_0 = M v0^2 / 2", "Study.*:Analyze.*"),
    Mutant("bisection-loose", "src/study/runner.cpp",
           "while ((hi - lo) > def.threshold_tol * hi) {", "while ((hi - lo) > 10.0 * def.threshold_tol * hi) {",
           "the damage-threshold bisection stops ten times too early", "Study.*:*Threshold*"),
    Mutant("eta0-no-sqrt", "src/study/analyze.cpp",
           "t.eta_0 = std::sqrt(t.E_d.value / (t.N_c * E_s));", "t.eta_0 = t.E_d.value / (t.N_c * E_s);",
           "eta_0 without the square root", "Analyze.*"),
    Mutant("jets-lab-frame", "src/run/event_record.cpp",
           "if (std::hypot(f.vx - ux, f.vy - uy) > v_jet) {", "if (std::hypot(f.vx, f.vy) > v_jet) {",
           "jet speeds in the lab frame, not the centre-of-mass frame", "Records.*:Analyze.*:*EventRecord*"),
    Mutant("collapse-no-moves", "src/analysis/finite_size.cpp",
           "constexpr int kMaxMoves = 50;", "constexpr int kMaxMoves = 1;",
           "the collapse's grid levels stop at their sub-box's face instead of following the valley", "Collapse.*"),
    Mutant("collapse-edge-as-error", "src/analysis/finite_size.cpp",
           "if (finite(edge[0]) && finite(edge[1])) {", "if (finite(edge[0]) || finite(edge[1])) {",
           "a collapse parameter whose interval reaches the box's edge on one side gets an error", "Collapse.*"),
    Mutant("exponent-3-points", "src/analysis/stats.hpp",
           "std::size_t min_exponent_points = 4;", "std::size_t min_exponent_points = 3;",
           "beta and gamma fitted through 3 grid points (one degree of freedom)", "AnalysisPipeline.*"),
]

SMOKE = ["mass-h", "hist-no-width", "moments-one-body"]


def find_once(m: Mutant) -> str | None:
    """The file's text when m.old occurs exactly once, else None."""
    path = ROOT / m.file
    if not path.is_file():
        return None
    text = path.read_text()
    return text if text.count(m.old) == 1 else None


class Pending:
    """Remembers the original text of a mutated file on disk, so a killed run can be undone."""

    def __init__(self, build: Path):
        self.path = build / "mutate-pending.json"

    def restore_leftover(self) -> None:
        if not self.path.exists():
            return
        rec = json.loads(self.path.read_text())
        (ROOT / rec["file"]).write_text(rec["text"])
        print(f"restored {rec['file']} from an interrupted run", flush=True)
        self.path.unlink()

    def set(self, file: str, text: str) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.path.write_text(json.dumps({"file": file, "text": text}))

    def clear(self) -> None:
        self.path.unlink(missing_ok=True)


def run(cmd: list[str], timeout: float, log) -> int:
    """Runs cmd with its output to log; a timeout counts as a failure (returns -1)."""
    try:
        p = subprocess.run(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT, timeout=timeout)
        return p.returncode
    except subprocess.TimeoutExpired:
        return -1


def configure(build: Path, log) -> None:
    if (build / "build.ninja").exists():
        return
    rc = run(["cmake", "-S", ".", "-B", str(build), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release"], 600, log)
    if rc != 0:
        sys.exit(f"mutate: configuring {build} failed; see {build / 'mutate.log'}")


def build_targets(build: Path, log) -> int:
    return run(["cmake", "--build", str(build), "-j", str(os.cpu_count() or 2), "--target", "fragsim",
                "fragsim_tests"], 1800, log)


def test_mutant(m: Mutant, build: Path, log, test_timeout: float) -> tuple[str, str]:
    """(outcome, how): killed / survived / invalid, and by what."""
    if build_targets(build, log) != 0:
        return "invalid", "does not compile"
    exe = str(build / "fragsim_tests")
    # The golden tests take a fraction of a second and catch most changes of the physics.
    rc = run([exe, f"--gtest_filter={m.focus}:Golden.*", "--gtest_fail_fast", "--gtest_brief=1"], test_timeout, log)
    if rc != 0:
        return "killed", "focus tests" + (" (timeout)" if rc == -1 else "")
    rc = run(["ctest", "--test-dir", str(build), "-j", str(os.cpu_count() or 2), "--stop-on-failure",
              "--timeout", str(int(test_timeout))], 4 * test_timeout + 600, log)
    if rc != 0:
        return "killed", "whole suite" + (" (timeout)" if rc == -1 else "")
    return "survived", "whole suite passed"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", help="comma-separated mutant ids")
    ap.add_argument("--smoke", action="store_true", help="the 3 mutants CI runs: " + ", ".join(SMOKE))
    ap.add_argument("--list", action="store_true", help="list the mutants and check that each is found once")
    ap.add_argument("--build-dir", default="build/mutate", help="build tree (default build/mutate)")
    ap.add_argument("--test-timeout", type=float, default=600.0, help="seconds per test run (default 600)")
    ap.add_argument("--markdown", help="also write the table to this file")
    args = ap.parse_args()

    ids = [m.id for m in MUTANTS]
    if len(set(ids)) != len(ids):
        sys.exit("mutate: duplicate mutant ids")
    if args.list:
        stale = 0
        for m in MUTANTS:
            ok = find_once(m) is not None
            stale += not ok
            print(f"{m.id:28s} {m.file:28s} {'ok   ' if ok else 'STALE'} {m.what}")
        print(f"{len(MUTANTS)} mutants, {stale} stale")
        return 1 if stale else 0
    chosen = MUTANTS
    if args.smoke:
        chosen = [m for m in MUTANTS if m.id in SMOKE]
    if args.only:
        want = args.only.split(",")
        unknown = [w for w in want if w not in ids]
        if unknown:
            print(f"mutate: unknown mutant id(s): {', '.join(unknown)}; see --list", file=sys.stderr)
            return 2
        chosen = [m for m in MUTANTS if m.id in want]

    build = (ROOT / args.build_dir).resolve()
    build.mkdir(parents=True, exist_ok=True)
    pending = Pending(build)
    pending.restore_leftover()
    log_path = build / "mutate.log"
    results: list[tuple[Mutant, str, str, float]] = []
    interrupted = False

    def on_term(signum, frame):  # SIGTERM: restore like Ctrl-C
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_term)
    t_all = time.monotonic()
    with open(log_path, "w") as log:
        configure(build, log)
        if build_targets(build, log) != 0:
            sys.exit(f"mutate: the unmutated source does not build; see {log_path}")
        for n, m in enumerate(chosen, 1):
            t0 = time.monotonic()
            text = find_once(m)
            if text is None:
                results.append((m, "stale", "text not found exactly once", 0.0))
                print(f"[{n}/{len(chosen)}] {m.id}: STALE (text not found exactly once in {m.file})", flush=True)
                continue
            print(f"[{n}/{len(chosen)}] {m.id}: {m.what} ...", end="", flush=True)
            log.write(f"\n===== mutant {m.id}: {m.file}\n")
            log.flush()
            pending.set(m.file, text)
            try:
                (ROOT / m.file).write_text(text.replace(m.old, m.new, 1))
                outcome, how = test_mutant(m, build, log, args.test_timeout)
            except KeyboardInterrupt:
                interrupted = True
                outcome, how = "interrupted", ""
            finally:
                (ROOT / m.file).write_text(text)
                pending.clear()
            dt = time.monotonic() - t0
            print(f" {outcome.upper()} ({how}, {dt:.0f} s)", flush=True)
            results.append((m, outcome, how, dt))
            if interrupted:
                break
        build_targets(build, log)  # leave the tree built from the restored source
    total = time.monotonic() - t_all

    counts = {k: sum(1 for r in results if r[1] == k) for k in ("killed", "survived", "stale", "invalid")}
    run_n = counts["killed"] + counts["survived"]
    score = f"{counts['killed']}/{run_n}" if run_n else "0/0"
    lines = ["| mutant | file | bug | outcome | by |", "|---|---|---|---|---|"]
    for m, outcome, how, dt in results:
        lines.append(f"| `{m.id}` | {m.file} | {m.what} | {outcome} | {how} |")
    summary = (f"{len(results)} mutants: {counts['killed']} killed, {counts['survived']} survived, "
               f"{counts['stale']} stale, {counts['invalid']} invalid; score {score}; {total / 60:.1f} min")
    print("\n".join(["", *lines, "", summary]))
    if args.markdown:
        Path(args.markdown).write_text("\n".join([*lines, "", summary, ""]))
    if interrupted:
        return 130
    return 0 if counts["survived"] == counts["stale"] == counts["invalid"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
