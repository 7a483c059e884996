#!/usr/bin/python3
"""The run viewer (viewer.html) in headless Chromium (registered by cmake/viewer_test.cmake).

Runs a small collision with snapshots, opens its viewer.html and checks:
  1. the page loads and draws: <body data-state="ready">, the title does not start with
     ERROR, and Chromium's log holds no console error or uncaught exception;
  2. the frame of the URL is the frame drawn (#frame=K, #t=F);
  3. two slider positions (the first and the last frame) give different screenshots;
  4. the page stays within its size budget (docs/VIEWER.md): at most
     BYTES_FIXED + BYTES_PER_POLYGON_FRAME * polygons * frames + BYTES_PER_SAMPLE * samples
     bytes. The R = 20 cm reference with run.snapshots=2 (2515 polygons, 23 frames) is
     about 1.6 MB under that budget (limit 2.1 MB); this test checks the same budget on a
     small run;
  5. the control: a copy whose embedded frames are damaged shows ERROR in its title, so
     the checks above can fail;
  6. the colour slots the page computes (<body data-slots>, per polygon) equal those computed
     here from frames.bin by the rule of docs/VIEWER.md (colour_slots in src/io/frames.cpp;
     this script's copy of the rule is first checked on the cases of its C++ tests,
     tests/io/test_frames.cpp): on the run at #frame=2 and at the last frame, and on a copy
     of the page whose fragment ids are replaced by a made-up history of many splits (ties
     in size, shuffled mass ranks, polygons without a fragment) at a middle and the last
     frame;
  7. rigid walls: the page of a small wall run (setup.kind = "wall") says it has one wall
     (<body data-walls="1">) and its screenshot of frame 0, the wall 6 cm from the disc, has
     pixels of the wall colour, the page of the collision above (no wall) none; and a copy of the collision's page whose frames file is
     rewritten as version 1 (the format before walls) still draws.
Exit 0 when all pass, 1 with a message when one fails, 77 (skip) when Chromium cannot run.
"""
import argparse
import base64
import os
import random
import re
import shutil
import struct
import subprocess
import sys
import time
import zlib

# The size budget (bytes): the page's template and script, then base64 (4/3) of the frames
# file's 20 bytes per polygon per frame plus the beam bits, and of 80 bytes per ledger sample.
BYTES_FIXED = 64_000
BYTES_PER_POLYGON_FRAME = 30.0
BYTES_PER_SAMPLE = 110.0


def fail(msg):
    print("check_viewer: FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def chromium(args, exe, url, profile, timeout=60):
    cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--no-default-browser-check",
           "--disable-extensions", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", "--hide-scrollbars", "--enable-logging=stderr", "--v=0",
           "--user-data-dir=" + profile, "--window-size=1000,1100", "--virtual-time-budget=4000"] + args + [url]
    env = dict(os.environ, DBUS_SESSION_BUS_ADDRESS="disabled:")
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    return p, time.time() - t0


def console_errors(stderr):
    """Console messages at error level and uncaught exceptions from Chromium's log."""
    bad = []
    for line in stderr.splitlines():
        if "CONSOLE" in line and ("Uncaught" in line or "ERROR" in line.split("CONSOLE")[0] or "error" in line.lower()):
            bad.append(line.strip())
    return bad


def page_state(dom):
    body = re.search(r"<body([^>]*)>", dom)
    title = re.search(r"<title>([^<]*)</title>", dom)
    attrs = dict(re.findall(r'data-(\w+)="([^"]*)"', body.group(1))) if body else {}
    return attrs, (title.group(1) if title else "")


WALL_RGB = (0x4F, 0x55, 0x5B)  # the band of a rigid wall (viewer.js WALL, picture.cpp kWall)


def a8(o):
    return (o + 7) // 8 * 8


def sections(b):
    """The counts of a frames file (layout: src/io/frames.hpp; version 1 or 2) and the offsets
    of its metadata, its bodies, its walls and its first frame."""
    if b[:8] != b"FSFRAMES":
        fail("a frames file that does not start with FSFRAMES")
    version, P, V, B, F, E, M, mask = struct.unpack_from("<8I", b, 8)
    if version not in (1, 2):
        fail("frames file version %d" % version)
    W = struct.unpack_from("<I", b, 40)[0] if version >= 2 else 0
    meta = 48 if version >= 2 else 40
    body = a8(meta + M)
    walls = a8(a8(a8(a8(a8(body + P) + 4 * (P + 1)) + 4 * V) + 4 * V) + 8 * B)
    return dict(version=version, P=P, V=V, B=B, F=F, E=E, M=M, mask=mask, W=W, meta=meta, body=body, walls=walls,
                frames=walls + 32 * W)


def as_version_1(b):
    """A version 2 frames file without walls written as version 1 (no wall count, 40-byte header)."""
    s = sections(b)
    if s["version"] != 2 or s["W"] != 0:
        fail("as_version_1 needs a version 2 file without walls")
    return b[:8] + struct.pack("<I", 1) + b[12:40] + b[48:]


def read_fragments(path):
    """(body per polygon, fragment ids per frame) of a frames file."""
    with open(path, "rb") as fh:
        b = fh.read()
    s = sections(b)
    P, F, mask = s["P"], s["F"], s["mask"]
    body = list(b[s["body"]:s["body"] + P])
    off = s["frames"]
    frames = []
    for _ in range(F):
        frames.append(list(struct.unpack_from("<%di" % P, b, off + 8 + 16 * P)))
        off = a8(off + 8 + 20 * P + mask)
    return body, frames


def claim_disc_slots(frags):
    """Slot b (0: disc A, 1: disc B) to the fragment of body b with the most polygons (ties: the
    one that holds it, then the lowest polygon; frags are in that order); the holder takes the
    other's slot."""
    for b in (0, 1):
        best = None
        for g in frags:
            if g["body"] != b:
                continue
            if best is None or g["count"] > best["count"] or (
                    g["count"] == best["count"] and g["slot"] == b and best["slot"] != b):
                best = g
        if best is None or best["slot"] == b:
            continue
        for g in frags:
            if g["slot"] == b:
                g["slot"] = best["slot"]
                break
        best["slot"] = b


def colour_slots(body, frames):
    """The colour slot of each polygon per frame, -1 without a fragment (docs/VIEWER.md)."""
    out, nxt, prev = [], 2, None
    for ids in frames:
        frags, by_id = [], {}  # in the order of their lowest polygon
        for k, i in enumerate(ids):
            if i < 0:
                continue
            g = by_id.get(i)
            if g is None:
                g = by_id[i] = {"first": k, "count": 0, "body": body[k], "slot": -1}
                frags.append(g)
            g["count"] += 1
            g["body"] = min(g["body"], body[k])
        if prev is None:
            claim_disc_slots(frags)
            for g in sorted(frags, key=lambda g: (g["body"], g["first"])):
                if g["slot"] < 0:
                    g["slot"], nxt = nxt, nxt + 1
        else:
            heir = {}
            for g in frags:
                p = prev[g["first"]]
                if p >= 0 and (p not in heir or heir[p]["count"] < g["count"]):
                    heir[p] = g
            for g in frags:
                p = prev[g["first"]]
                if p >= 0 and heir[p] is g:
                    g["slot"] = p
                else:
                    g["slot"], nxt = nxt, nxt + 1
            claim_disc_slots(frags)
        slots = [by_id[i]["slot"] if i >= 0 else -1 for i in ids]
        out.append(slots)
        prev = slots
    return out


def check_rule():
    """This script's rule against the expectations of the C++ test of colour_slots."""
    body = [1, 1, 1, 1, 1, 0, 0, 0, 0, 0]
    ids = [[0, 0, 0, 0, 0, 1, 1, 1, 1, 1], [1, 1, 1, 1, 1, 0, 0, 0, 0, 0], [3, 3, 1, 1, 1, 0, 0, 0, 0, 0],
           [2, 2, 0, 0, 0, 1, 1, 3, 3, 4], [4, 4, 2, 2, 2, 1, 1, 0, 0, 3], [4, 4, 2, 2, -1, 1, 1, 0, 0, 3],
           [4, 4, 2, 2, 5, 1, 1, 0, 0, 3]]
    want = [[1, 1, 1, 1, 1, 0, 0, 0, 0, 0]] * 2 + [[2, 2, 1, 1, 1, 0, 0, 0, 0, 0]] + \
           [[2, 2, 1, 1, 1, 0, 0, 3, 3, 4]] * 2 + [[2, 2, 1, 1, -1, 0, 0, 3, 3, 4], [2, 2, 1, 1, 5, 0, 0, 3, 3, 4]]
    got = colour_slots(body, ids)
    if got != want:
        fail("this script's colour-slot rule disagrees with tests/io/test_frames.cpp: %s, not %s" % (got, want))
    # Frames.EachDiscsColourGoesToItsLargestFragment: disc A's slot 0 moves to its largest fragment.
    body = [0] * 10 + [1] * 4
    ids = [[0] * 10 + [1] * 4, [0] * 6 + [1] * 4 + [2] * 4, [2, 2, 2, 3, 3, 3, 1, 1, 1, 1, 0, 0, 0, 0]]
    want = [[0] * 10 + [1] * 4, [0] * 6 + [2] * 4 + [1] * 4, [2, 2, 2, 3, 3, 3, 0, 0, 0, 0, 1, 1, 1, 1]]
    got = colour_slots(body, ids)
    if got != want or colour_slots(body, ids[2:]) != want[2:]:
        fail("this script's disc-slot rule disagrees with tests/io/test_frames.cpp: %s, not %s" % (got, want))


def made_up_history(body, F, seed=20):
    """Fragment ids for F frames of polygons that start as one fragment per body and split
    at random (sometimes into equal halves), with the ids shuffled every frame as mass ranks
    shuffle, and now and then a polygon without a fragment."""
    rnd = random.Random(seed)
    P = len(body)
    groups = [[k for k in range(P) if body[k] == b] for b in sorted(set(body))]
    frames = []
    for t in range(F):
        if t > 0:
            for g in list(groups):
                if len(g) >= 2 and rnd.random() < 0.06:
                    groups.remove(g)
                    g = g[:]
                    rnd.shuffle(g)
                    cut = len(g) // 2 if rnd.random() < 0.5 else rnd.randint(1, len(g) - 1)
                    groups += [sorted(g[:cut]), sorted(g[cut:])]
        perm = list(range(len(groups)))
        rnd.shuffle(perm)
        ids = [-1] * P
        for gi, g in enumerate(groups):
            for k in g:
                ids[k] = perm[gi]
        if t > 0 and rnd.random() < 0.3:
            ids[rnd.randrange(P)] = -1
        frames.append(ids)
    return frames


def with_fragments(html, frames):
    """The page with the fragment ids of its embedded frames file replaced."""
    m = re.search(r'(<script id="frames" type="application/octet-stream">)([^<]*)(</script>)', html)
    if not m:
        fail("no embedded frames in viewer.html")
    raw = bytearray(base64.b64decode(m.group(2)))
    s = sections(raw)
    P, mask, off = s["P"], s["mask"], s["frames"]
    for ids in frames:
        struct.pack_into("<%di" % P, raw, off + 8 + 16 * P, *ids)
        off = a8(off + 8 + 20 * P + mask)
    return html[:m.start(2)] + base64.b64encode(bytes(raw)).decode() + html[m.end(2):]


def with_frames(html, transform):
    """The page with its embedded frames file replaced by transform(bytes)."""
    m = re.search(r'(<script id="frames" type="application/octet-stream">)([^<]*)(</script>)', html)
    if not m:
        fail("no embedded frames in viewer.html")
    raw = transform(base64.b64decode(m.group(2)))
    return html[:m.start(2)] + base64.b64encode(bytes(raw)).decode() + html[m.end(2):]


def png_pixels(path):
    """(width, height, rows of (r, g, b) tuples) of an 8-bit RGB or RGBA, non-interlaced PNG
    (Chromium's screenshots), decoded here so that the script needs no site packages."""
    with open(path, "rb") as fh:
        b = fh.read()
    if b[:8] != b"\x89PNG\r\n\x1a\n":
        fail(path + " is not a PNG")
    pos, idat, w = 8, b"", 0
    while pos < len(b):
        n, kind = struct.unpack_from(">I4s", b, pos)
        data = b[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", data)
            if depth != 8 or colour not in (2, 6) or interlace:
                fail("%s: a PNG this script cannot read (depth %d, colour type %d)" % (path, depth, colour))
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += data
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), w * bpp, [], bytearray(w * bpp)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + prev[i]) & 255
            elif f == 3:
                line[i] = (line[i] + (a + prev[i]) // 2) & 255
            elif f == 4:
                p = a + prev[i] - c
                pa, pb, pc = abs(p - a), abs(p - prev[i]), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else prev[i] if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def wall_pixels(path):
    """The number of pixels of the wall colour in a screenshot."""
    _, _, rows = png_pixels(path)
    return sum(1 for row in rows for px in row if px == WALL_RGB)


def compare_slots(dom, k, want, what):
    attrs, title = page_state(dom)
    if attrs.get("state") != "ready" or attrs.get("frame") != str(k):
        fail("%s: frame %d not drawn (state %r, frame %r, title %r)" % (what, k, attrs.get("state"), attrs.get("frame"), title))
    got = [int(v) for v in attrs.get("slots", "").split(",") if v != ""]
    if got != want:
        bad = [i for i in range(min(len(got), len(want))) if got[i] != want[i]]
        fail("%s, frame %d: the viewer's colour slots differ from the rule's (%d vs %d polygons; first polygons "
             "that differ %s: viewer %s, rule %s)" % (what, k, len(got), len(want), bad[:5],
                                                      [got[i] for i in bad[:5]], [want[i] for i in bad[:5]]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fragsim", required=True)
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()

    if not shutil.which(a.chromium) and not os.path.exists(a.chromium):
        print("check_viewer: SKIP: no Chromium at " + a.chromium)
        sys.exit(77)
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    run = os.path.join(a.work, "run")
    t0 = time.time()
    p = subprocess.run([a.fragsim, "run", os.path.join(a.source, "examples", "reference.toml"),
                        "--set", "collision.R_A=5", "--set", "run.snapshots=4", "-q", "--out", run],
                       capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        fail("fragsim run failed (%d): %s" % (p.returncode, p.stderr))
    print("check_viewer: run took %.1f s" % (time.time() - t0))
    viewer = os.path.join(run, "viewer.html")
    if not os.path.exists(viewer):
        fail("no viewer.html in " + run)

    # The budget, from the frames file's header.
    with open(os.path.join(run, "frames.bin"), "rb") as fh:
        head = sections(fh.read())
    P, F, E = head["P"], head["F"], head["E"]
    size = os.path.getsize(viewer)
    budget = BYTES_FIXED + BYTES_PER_POLYGON_FRAME * P * F + BYTES_PER_SAMPLE * E
    print("check_viewer: viewer.html %d bytes for %d polygons x %d frames, %d ledger samples (budget %d)"
          % (size, P, F, E, budget))
    if size > budget:
        fail("viewer.html is %d bytes, over its budget of %d" % (size, budget))

    url = "file://" + os.path.abspath(viewer)
    profile = os.path.join(a.work, "profile")
    # 1-2: it loads and draws the frame asked for, without errors.
    p, dt = chromium(["--dump-dom"], a.chromium, url + "#frame=2", profile)
    if p.returncode != 0 and not p.stdout:
        print("check_viewer: SKIP: Chromium did not run (%d): %s" % (p.returncode, p.stderr[-2000:]))
        sys.exit(77)
    attrs, title = page_state(p.stdout)
    errs = console_errors(p.stderr)
    print("check_viewer: #frame=2 -> state %s, frame %s of %s, title %r (%.1f s)"
          % (attrs.get("state"), attrs.get("frame"), attrs.get("frames"), title, dt))
    if title.startswith("ERROR"):
        fail("the viewer reports an error: " + title)
    if errs:
        fail("console errors:\n  " + "\n  ".join(errs))
    if attrs.get("state") != "ready":
        fail("the viewer did not draw (state %r)" % attrs.get("state"))
    if attrs.get("frame") != "2" or attrs.get("frames") != str(F):
        fail("#frame=2 drew frame %s of %s, not 2 of %d" % (attrs.get("frame"), attrs.get("frames"), F))

    # 6: the page's colour slots, against the rule computed here: on the run...
    check_rule()
    body, ids = read_fragments(os.path.join(run, "frames.bin"))
    want = colour_slots(body, ids)
    compare_slots(p.stdout, 2, want[2], "the run")
    q, dt = chromium(["--dump-dom"], a.chromium, url + "#frame=-1", profile)
    compare_slots(q.stdout, F - 1, want[F - 1], "the run")
    sizes = {}
    for i, sl in zip(ids[-1], want[-1]):
        if i >= 0:
            sizes[sl] = sizes.get(sl, 0) + 1
    big = sorted(sizes.items(), key=lambda kv: -kv[1])[:4]
    print("check_viewer: colour slots of the run match the rule at frames 2 and %d: %d slots, largest fragments of "
          "the last frame (slot: polygons) %s" % (F - 1, max(want[-1]) + 1, ", ".join("%d: %d" % kv for kv in big)))
    # ... and on a made-up history of many splits.
    made_up = made_up_history(body, F)
    want = colour_slots(body, made_up)
    with open(viewer, encoding="utf-8") as fh:
        page = with_fragments(fh.read(), made_up)
    lineage = os.path.join(a.work, "lineage.html")
    with open(lineage, "w", encoding="utf-8") as fh:
        fh.write(page)
    for k in (F // 2, F - 1):
        q, dt = chromium(["--dump-dom"], a.chromium, "file://" + os.path.abspath(lineage) + "#frame=%d" % k, profile)
        if console_errors(q.stderr):
            fail("console errors on the made-up history:\n  " + "\n  ".join(console_errors(q.stderr)))
        compare_slots(q.stdout, k, want[k], "a made-up history")
    print("check_viewer: colour slots of a made-up history (%d fragments at the end, %d slots) match the rule at "
          "frames %d and %d" % (len(set(i for i in made_up[-1] if i >= 0)), max(want[-1]) + 1, F // 2, F - 1))

    # 3: two slider positions, two different pictures.
    shots = []
    for frag in ("#frame=0", "#t=1"):
        png = os.path.join(a.work, "shot_%d.png" % len(shots))
        p, dt = chromium(["--screenshot=" + png], a.chromium, url + frag, profile)
        errs = console_errors(p.stderr)
        if errs:
            fail("console errors at %s:\n  %s" % (frag, "\n  ".join(errs)))
        if not os.path.exists(png) or os.path.getsize(png) < 5000:
            fail("no screenshot at " + frag + ": " + p.stderr[-2000:])
        with open(png, "rb") as fh:
            shots.append(fh.read())
        print("check_viewer: screenshot %s: %d bytes (%.1f s)" % (frag, len(shots[-1]), dt))
    if shots[0] == shots[1]:
        fail("the first and the last frame give the same screenshot")

    # 7: walls. A wall run's page draws its wall; the collision's (no wall) has no wall pixel.
    wall_run = os.path.join(a.work, "wall_run")
    p = subprocess.run([a.fragsim, "run", os.path.join(a.source, "examples", "reference.toml"),
                        "--set", "setup.kind=wall", "--set", "collision.R_A=5", "--set", "collision.v0=3000",
                        "--set", "collision.gap_rel=6", "--set", "wall.alpha_deg=30", "--set", "run.snapshots=2",
                        "-q", "--out", wall_run],
                       capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        fail("the wall run failed (%d): %s" % (p.returncode, p.stderr))
    with open(os.path.join(wall_run, "frames.bin"), "rb") as fh:
        ws = sections(fh.read())
    if ws["version"] != 2 or ws["W"] != 1:
        fail("the wall run's frames.bin is version %d with %d walls, not version 2 with 1" % (ws["version"], ws["W"]))
    wall_url = "file://" + os.path.abspath(os.path.join(wall_run, "viewer.html"))
    q, dt = chromium(["--dump-dom"], a.chromium, wall_url + "#frame=0", profile)
    attrs, title = page_state(q.stdout)
    if console_errors(q.stderr) or attrs.get("state") != "ready" or attrs.get("walls") != "1":
        fail("the wall run's page: state %r, walls %r, title %r, console errors %s"
             % (attrs.get("state"), attrs.get("walls"), title, console_errors(q.stderr)))
    # Frame 0: the wall is 6 cm from the disc, outside the box of the pieces; the view holds it.
    png = os.path.join(a.work, "wall.png")
    q, dt = chromium(["--screenshot=" + png], a.chromium, wall_url + "#frame=0", profile)
    if console_errors(q.stderr) or not os.path.exists(png):
        fail("no screenshot of the wall run: " + q.stderr[-2000:])
    count = wall_pixels(png)
    plain = wall_pixels(os.path.join(a.work, "shot_0.png"))
    print("check_viewer: wall-coloured pixels: wall run %d (frame 0), collision %d" % (count, plain))
    if count < 2000:
        fail("the wall run's page shows %d pixels of the wall colour at frame 0: the wall is not drawn or not in view" % count)
    if plain != 0:
        fail("the collision's page (no wall) has %d pixels of the wall colour" % plain)
    # A version 1 file (before walls) still draws, the same frame as its version 2 original.
    with open(viewer, encoding="utf-8") as fh:
        old = with_frames(fh.read(), as_version_1)
    old_page = os.path.join(a.work, "version1.html")
    with open(old_page, "w", encoding="utf-8") as fh:
        fh.write(old)
    q, dt = chromium(["--dump-dom"], a.chromium, "file://" + os.path.abspath(old_page) + "#frame=2", profile)
    attrs, title = page_state(q.stdout)
    if console_errors(q.stderr) or attrs.get("state") != "ready" or attrs.get("walls") != "0":
        fail("a version 1 frames file: state %r, walls %r, title %r, console errors %s"
             % (attrs.get("state"), attrs.get("walls"), title, console_errors(q.stderr)))
    compare_slots(q.stdout, 2, colour_slots(body, ids)[2], "a version 1 frames file")
    print("check_viewer: a version 1 frames file draws (frame 2, its colour slots match)")

    # 5: the control. Damaged frames must be reported as an error.
    with open(viewer, encoding="utf-8") as fh:
        html = fh.read()
    m = re.search(r'(<script id="frames" type="application/octet-stream">)([^<]*)(</script>)', html)
    if not m:
        fail("no embedded frames in viewer.html")
    raw = bytearray(base64.b64decode(m.group(2)))
    raw[0:8] = b"BROKEN!!"
    broken = os.path.join(a.work, "broken.html")
    with open(broken, "w", encoding="utf-8") as fh:
        fh.write(html[:m.start(2)] + base64.b64encode(bytes(raw)).decode() + html[m.end(2):])
    p, dt = chromium(["--dump-dom"], a.chromium, "file://" + os.path.abspath(broken) + "#frame=1", profile)
    attrs, title = page_state(p.stdout)
    print("check_viewer: control (damaged frames) -> state %s, title %r (%.1f s)" % (attrs.get("state"), title, dt))
    if not title.startswith("ERROR") or attrs.get("state") != "error":
        fail("damaged frames were not reported: title %r, state %r" % (title, attrs.get("state")))
    if not console_errors(p.stderr):
        fail("damaged frames left no console error in Chromium's log, so the console check cannot fail")
    print("check_viewer: all checks passed")


if __name__ == "__main__":
    main()
