#!/usr/bin/env python3
"""The files a run writes for ParaView and OVITO, read by readers that are not fragsim's.

- vtk/*.vtp and states.pvd: VTK's own XML reader (Debian's python3-vtk9), and the .pvd as
  XML against the ParaView collection layout.
- particles/particles_*.xyz: ASE's extended XYZ reader (Debian's python3-ase).
- particles/bonds_*.dump: a strict parser of LAMMPS's "dump local" text format written here
  from the format's description (ITEM: TIMESTEP, ITEM: NUMBER OF ENTRIES, ITEM: BOX BOUNDS
  with three lines, ITEM: ENTRIES with the column names, then exactly that many rows).

Two runs, so that breaking, walls and two bodies are all in the files: a disc shot at a
wall hard enough to break, and two unequal discs off centre. Each is checked against its
own summary.json (polygon and beam counts, total mass, fragments) and across the formats
(the same polygons at the same places in VTK and XYZ, the same beams in VTK and the dump).

Usage: foreign_readers.py FRAGSIM_BINARY WORK_DIR. Exits 0 on success; a missing foreign
reader is a failure (scripts/setup.sh installs both), not a skip.
"""
import glob
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
from ase.io import read as ase_read
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def read_vtp(path):
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    check(r.GetErrorCode() == 0, f"VTK could not read {path}")
    return r.GetOutput()


def cell_array(pd, name):
    a = pd.GetCellData().GetArray(name)
    check(a is not None, f"cell array {name!r} missing")
    return vtk_to_numpy(a)


def parse_dump_local(path):
    """Strict reader of one LAMMPS dump local frame; returns (timestep, box, columns, rows)."""
    with open(path) as f:
        lines = f.read().split("\n")
    check(lines[-1] == "", f"{path}: must end with a newline")
    lines = lines[:-1]
    check(lines[0] == "ITEM: TIMESTEP", f"{path}: line 1 must be 'ITEM: TIMESTEP'")
    step = int(lines[1])
    check(lines[2] == "ITEM: NUMBER OF ENTRIES", f"{path}: line 3 must be 'ITEM: NUMBER OF ENTRIES'")
    n = int(lines[3])
    check(lines[4].startswith("ITEM: BOX BOUNDS"), f"{path}: line 5 must be 'ITEM: BOX BOUNDS ...'")
    flags = lines[4].split()[3:]
    check(len(flags) == 3 and all(len(x) == 2 and set(x) <= set("pfsm") for x in flags),
          f"{path}: three boundary flags expected, got {flags}")
    box = [tuple(float(v) for v in lines[5 + k].split()) for k in range(3)]
    check(all(len(b) == 2 and b[0] < b[1] for b in box), f"{path}: box bounds must be lo < hi pairs")
    check(lines[8].startswith("ITEM: ENTRIES "), f"{path}: line 9 must be 'ITEM: ENTRIES' and the columns")
    cols = lines[8].split()[2:]
    rows = lines[9:]
    check(len(rows) == n, f"{path}: {n} entries announced, {len(rows)} rows found")
    data = np.array([[float(v) for v in row.split()] for row in rows]).reshape(n, len(cols))
    return step, box, cols, data


def run(binary, out, args):
    shutil.rmtree(out, ignore_errors=True)
    cfg = out + ".toml"
    with open(cfg, "w") as f:
        f.write("[collision]\nseed = 2\n")
    cmd = [binary, "run", cfg, "--out", out, "-q", "--set", "run.snapshots=3", "--set", "run.threads=1"] + args
    p = subprocess.run(cmd, capture_output=True, text=True)
    check(p.returncode == 0, f"{' '.join(cmd)} failed: {p.stdout}{p.stderr}")
    return json.load(open(os.path.join(out, "summary.json")))


def check_run(out, summary, walls):
    d = summary["derived"]
    n_poly = d["polygons_A"] + d["polygons_B"]
    n_beams_final = d["N_c"] - summary["outcome"]["broken"]
    m_tot = d["M_tot_g"]

    # The collection: every data set exists, parts 0 (polygons) and 1 (beams), 2 (walls) with walls.
    pvd = ET.parse(os.path.join(out, "states.pvd")).getroot()
    check(pvd.tag == "VTKFile" and pvd.get("type") == "Collection", "states.pvd is not a VTK collection")
    sets = pvd.find("Collection").findall("DataSet")
    parts = {}
    for s in sets:
        check(os.path.isfile(os.path.join(out, s.get("file"))), f"states.pvd names a missing {s.get('file')}")
        parts.setdefault(float(s.get("timestep")), set()).add(int(s.get("part")))
    want = {0, 1, 2} if walls else {0, 1}
    check(len(parts) >= 3 and all(p == want for p in parts.values()),
          f"every time of states.pvd must have the parts {want}: {parts}")

    tags = sorted(os.path.basename(p)[len("state_"):-len(".vtp")] for p in glob.glob(os.path.join(out, "vtk", "state_*.vtp")))
    check(len(tags) >= 2, f"expected numbered states, got {tags}")
    for tag in tags + ["final"]:
        poly = read_vtp(os.path.join(out, "vtk", "final.vtp" if tag == "final" else f"state_{tag}.vtp"))
        beams = read_vtp(os.path.join(out, "vtk", f"beams_{tag}.vtp"))
        check(poly.GetNumberOfPolys() == n_poly, f"state_{tag}: {poly.GetNumberOfPolys()} polygons, not {n_poly}")
        check(beams.GetNumberOfPoints() == n_poly, f"beams_{tag}: one point per polygon expected")
        nb = beams.GetNumberOfLines()
        check(0 < nb <= d["N_c"], f"beams_{tag}: {nb} beams of {d['N_c']}")
        load = cell_array(beams, "load")
        check(np.all(load == cell_array(beams, "stretch_term") + cell_array(beams, "bend_term")),
              f"beams_{tag}: load must be the sum of its two terms")
        # An intact beam at a step boundary has not reached the breaking rule (p < 1).
        check(load.max() < 1.0, f"beams_{tag}: an intact beam has load {load.max()} >= 1")
        strain = cell_array(beams, "strain")
        check(np.all(np.isfinite(strain)) and np.all(cell_array(beams, "rotation") >= 0.0), f"beams_{tag}: bad terms")

        xyz = ase_read(os.path.join(out, "particles", f"particles_{tag}.xyz"), format="extxyz")
        check(len(xyz) == n_poly, f"particles_{tag}.xyz: {len(xyz)} particles, not {n_poly}")
        check(np.array_equal(xyz.arrays["id"], np.arange(1, n_poly + 1)), "ids must be 1 .. n")
        # The same centroids in the VTK beams file (its points) and the XYZ positions, bit for bit.
        pts = vtk_to_numpy(beams.GetPoints().GetData())
        check(np.array_equal(pts[:, :2], xyz.positions[:, :2]), f"{tag}: XYZ and VTK centroids differ")
        check(abs(xyz.arrays["mass"].sum() - m_tot) <= 1e-9 * m_tot, f"{tag}: masses sum to {xyz.arrays['mass'].sum()}")
        check(set(np.unique(xyz.arrays["body"])) <= {0, 1}, f"{tag}: body must be 0 or 1")
        check(np.array_equal(xyz.arrays["fragment"], cell_array(poly, "fragment")), f"{tag}: fragments differ")
        check(np.array_equal(xyz.arrays["body"], cell_array(poly, "body")), f"{tag}: bodies differ")
        check(xyz.arrays["velo"].shape == (n_poly, 3), f"{tag}: velo must have 3 components")

        step, box, cols, rows = parse_dump_local(os.path.join(out, "particles", f"bonds_{tag}.dump"))
        check(step == xyz.info["step"], f"{tag}: dump timestep {step} and XYZ step {xyz.info['step']} differ")
        check(cols == ["index", "batom1", "batom2", "strain", "rotation", "stretch_term", "bend_term", "load"],
              f"{tag}: columns {cols}")
        check(len(rows) == nb, f"{tag}: {len(rows)} bonds in the dump, {nb} lines in VTK")
        check(np.array_equal(rows[:, 0], np.arange(1, nb + 1)), f"{tag}: bond indices must be 1 .. n")
        check(rows[:, 1:3].min() >= 1 and rows[:, 1:3].max() <= n_poly, f"{tag}: bond ends outside the ids")
        conn = vtk_to_numpy(beams.GetLines().GetConnectivityArray()).reshape(-1, 2) + 1
        check(np.array_equal(conn, rows[:, 1:3].astype(int)), f"{tag}: VTK and dump beams differ")
        check(np.array_equal(rows[:, 7], load), f"{tag}: VTK and dump loads differ")
        lo, hi = np.array([b[0] for b in box[:2]]), np.array([b[1] for b in box[:2]])
        check(np.all(xyz.positions[:, :2] >= lo) and np.all(xyz.positions[:, :2] <= hi), f"{tag}: outside the box")

    final_poly = read_vtp(os.path.join(out, "vtk", "beams_final.vtp"))
    check(final_poly.GetNumberOfLines() == n_beams_final,
          f"final: {final_poly.GetNumberOfLines()} beams, the summary says {n_beams_final}")
    frag = ase_read(os.path.join(out, "particles", "particles_final.xyz"), format="extxyz").arrays["fragment"]
    check(len(np.unique(frag)) == summary["outcome"]["fragments"], "final: fragment count differs from the summary")
    if walls:
        w = read_vtp(os.path.join(out, "vtk", "walls.vtp"))
        check(w.GetNumberOfLines() >= 1, "walls.vtp has no wall")
        nrm = vtk_to_numpy(w.GetCellData().GetArray("normal"))
        check(np.allclose(np.linalg.norm(nrm, axis=1), 1.0), "wall normals must be unit vectors")


def main():
    binary, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    cases = [
        ("wall", ["--set", "setup.kind=wall", "--set", "collision.R_A=4", "--set", "collision.v0=4000"], True),
        ("pair", ["--set", "collision.R_A=4", "--set", "collision.R_B_rel=0.6", "--set", "collision.b_rel=0.3",
                  "--set", "collision.v0=3000"], False),
    ]
    for name, args, walls in cases:
        out = os.path.join(work, name)
        s = run(binary, out, args)
        check(s["outcome"]["broken"] > 0, f"{name}: the case must break beams to test their removal")
        check_run(out, s, walls)
        print(f"{name}: VTK, XYZ and dump local files read and consistent")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
