#!/usr/bin/python3
"""The study report (index.html) fits the browser window (registered by cmake/viewer_test.cmake).

Runs a small study with two variants and a refinement (so that the widest tables, the variants
and "By radius", are on the page), opens a copy of its index.html in headless Chromium at each
width (1280 and 1920 px), and checks, by a script injected into the copy:
  1. the page does not scroll sideways: document.scrollingElement.scrollWidth <= the window width;
  2. no table is cut off: every <table> ends inside the box that holds it (a table wider than its
     box scrolls inside it, which hides columns as the 1280 px page once did);
  3. the control: a copy whose first table is forced 3000 px wide fails check 2, and one whose
     body is forced 3000 px wide fails check 1, so the checks can fail.
Exit 0 when all pass, 1 with a message when one fails, 77 (skip) when Chromium cannot run.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

WIDTHS = (1280, 1920)

STUDY = """[study]
name = "report width check"
radii = [3.0, 4.0, 5.0]
eta = [0.6, 1.0, 1.4, 2.0]
n_events = 1
calibration_events = 1
threshold_events = 1
picture_eta = [1.0]

[study.vary]
"material.t_theta_deg" = [8.0]

[study.refine]
n_events = 1
max_points = 2
"""

# Measures the page after layout and writes the result into <body data-fit="...">, which
# --dump-dom prints.
PROBE = """<script>
window.addEventListener('load', () => {
  const vw = window.innerWidth;
  const sw = document.scrollingElement.scrollWidth;
  const cut = [];
  for (const t of document.querySelectorAll('table')) {
    const box = t.parentElement.getBoundingClientRect();
    const r = t.getBoundingClientRect();
    if (r.right > box.right + 1 || r.right > vw + 1) {
      const sec = t.closest('section');
      const h = t.parentElement.querySelector('h3') || (sec && sec.querySelector('h2'));
      cut.push({table: h ? h.textContent : '?', right: Math.round(r.right), box: Math.round(box.right)});
    }
  }
  document.body.setAttribute('data-fit', JSON.stringify({viewport: vw, scroll_width: sw, cut: cut}));
});
</script>
"""


def fail(msg):
    print("check_report_width: FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def measure(chromium, page, width, profile):
    cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--no-default-browser-check",
           "--disable-extensions", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", "--hide-scrollbars", "--user-data-dir=" + profile,
           "--window-size=%d,2000" % width, "--virtual-time-budget=3000", "--dump-dom", "file://" + page]
    env = dict(os.environ, DBUS_SESSION_BUS_ADDRESS="disabled:")
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)
    m = re.search(r'<body[^>]*data-fit="([^"]*)"', p.stdout)
    if not m:
        return None, p.stderr[-2000:]
    return json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&")), ""


def problems(fit, width):
    out = []
    if fit["scroll_width"] > width:
        out.append("the page is %d px wide in a %d px window" % (fit["scroll_width"], width))
    for c in fit["cut"]:
        out.append("the table '%s' ends at %d px, its box at %d px" % (c["table"], c["right"], c["box"]))
    return out


def with_probe(src, dst, extra_css=""):
    html = open(src, encoding="utf-8").read()
    if extra_css:
        html = html.replace("</style>", extra_css + "\n</style>", 1)
    html = html.replace("</body>", PROBE + "</body>", 1)
    with open(dst, "w", encoding="utf-8") as f:
        f.write(html)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fragsim", required=True)
    ap.add_argument("--chromium", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--report", help="check this report's index.html instead of making one (no controls)")
    a = ap.parse_args()
    if not shutil.which(a.chromium) and not os.path.exists(a.chromium):
        print("check_report_width: SKIP: no Chromium at " + a.chromium)
        return 77
    if not a.report and not shutil.which("gnuplot"):
        print("check_report_width: SKIP: no gnuplot on PATH, so no report to check (apt-get install -y gnuplot-nox)")
        return 77
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    if a.report:
        page = os.path.join(os.path.dirname(os.path.abspath(a.report)), "index_probe.html")
        with_probe(a.report, page)
        bad_any = False
        for w in WIDTHS:
            fit, log = measure(a.chromium, page, w, os.path.join(a.work, "profile"))
            if fit is None:
                fail("Chromium gave no measurement: " + log)
            bad = problems(fit, w)
            print("check_report_width: %d px: %s" % (w, "; ".join(bad) if bad else "fits"))
            bad_any = bad_any or bool(bad)
        os.remove(page)
        return 1 if bad_any else 0
    study = os.path.join(a.work, "wide.toml")
    with open(study, "w") as f:
        f.write(STUDY)
    out = os.path.join(a.work, "study")
    p = subprocess.run([a.fragsim, "study", study, "-q", "-j", "2", "--out", out], capture_output=True, text=True)
    if p.returncode != 0:
        fail("fragsim study exited %d: %s" % (p.returncode, p.stderr[-2000:]))
    report = os.path.join(out, "report", "index.html")
    page = os.path.join(out, "report", "index_probe.html")
    with_probe(report, page)
    html = open(report, encoding="utf-8").read()
    for needed in ('id="variants"', 'id="refinement"', "By radius"):
        if needed not in html:
            fail("the report lacks %s, so the check would not see its widest tables" % needed)
    profile = os.path.join(a.work, "profile")
    for w in WIDTHS:
        fit, log = measure(a.chromium, page, w, profile)
        if fit is None:
            print("check_report_width: SKIP: Chromium gave no measurement: " + log)
            return 77
        if fit["viewport"] != w:
            fail("the window is %d px wide, not %d" % (fit["viewport"], w))
        bad = problems(fit, w)
        if bad:
            fail("at %d px: %s" % (w, "; ".join(bad)))
        print("check_report_width: %d px: page %d px wide, no table cut off" % (w, fit["scroll_width"]))
    # The controls: a forced-wide table, and a forced-wide page, are seen.
    controls = [("table", "section table { min-width: 3000px; }"), ("page", "body { min-width: 3000px; }")]
    for name, css in controls:
        ctl = os.path.join(out, "report", "index_control_%s.html" % name)
        with_probe(report, ctl, css)
        fit, log = measure(a.chromium, ctl, WIDTHS[0], profile)
        if fit is None:
            fail("the control (%s) gave no measurement: %s" % (name, log))
        if not problems(fit, WIDTHS[0]):
            fail("the control with a %s forced 3000 px wide passed: the check cannot fail" % name)
    print("check_report_width: the controls (a table and the page forced 3000 px wide) fail as they should")
    return 0


if __name__ == "__main__":
    sys.exit(main())
