// fragsim viewer (src/io/viewer/viewer.js), embedded into viewer.html at build time.
// Reads the frames file embedded in the page (layout: src/io/frames.hpp, docs/VIEWER.md),
// draws frame by frame on a canvas and plots the energy ledger below. Any error is made
// visible: the title starts with "ERROR", a message is shown and logged (the headless test,
// tests/viewer/check_viewer.py, relies on it). When a frame is drawn, the body element has
// data-state="ready", data-frame="K", data-slots, the colour slot of each polygon in that
// frame, comma-separated, and data-walls, the number of rigid walls (on an error,
// data-state="error").
"use strict";
(function () {
  const $ = (id) => document.getElementById(id);

  function fail(msg) {
    console.error("fragsim viewer: " + msg);
    document.title = "ERROR: " + msg;
    const box = $("error");
    if (box) {
      box.textContent = "The viewer stopped: " + msg;
      box.hidden = false;
    }
    document.body.dataset.state = "error";
  }
  window.addEventListener("error", (e) => fail((e.message || "error") + (e.lineno ? " (line " + e.lineno + ")" : "")));
  window.addEventListener("unhandledrejection", (e) => fail(String(e.reason)));

  // ---- the frames file ----
  function decodeBase64(text) {
    const bin = atob(text.replace(/\s+/g, ""));
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return bytes.buffer;
  }

  function parseFrames(buf) {
    if (new Uint8Array(new Uint16Array([1]).buffer)[0] !== 1) throw new Error("this viewer needs a little-endian machine");
    const dv = new DataView(buf);
    const magic = String.fromCharCode(...new Uint8Array(buf, 0, 8));
    if (magic !== "FSFRAMES") throw new Error("the embedded data is not a frames file (magic " + magic + ")");
    const u32 = (o) => dv.getUint32(o, true);
    const version = u32(8);
    if (version !== 1 && version !== 2) throw new Error("frames file version " + version + "; this viewer reads versions 1 and 2");
    const P = u32(12), V = u32(16), B = u32(20), F = u32(24), E = u32(28), M = u32(32), maskBytes = u32(36);
    const W = version >= 2 ? u32(40) : 0;  // rigid walls (version 1 has none, and a 40-byte header)
    const a8 = (o) => Math.ceil(o / 8) * 8;
    let off = version >= 2 ? 48 : 40;
    const meta = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, off, M)));
    off = a8(off + M);
    const body = new Uint8Array(buf, off, P); off = a8(off + P);
    const vbeg = new Uint32Array(buf, off, P + 1); off = a8(off + 4 * (P + 1));
    const refx = new Float32Array(buf, off, V); off = a8(off + 4 * V);
    const refy = new Float32Array(buf, off, V); off = a8(off + 4 * V);
    const beams = new Uint32Array(buf, off, 2 * B); off = a8(off + 8 * B);
    const walls = [];  // [x, y, nx, ny]: a point of the line, the unit normal into free space (cm)
    for (let i = 0; i < W; ++i, off += 32) walls.push([0, 1, 2, 3].map((k) => dv.getFloat64(off + 8 * k, true)));
    const frames = [];
    for (let f = 0; f < F; ++f) {
      const o = off + 8;
      frames.push({
        time: dv.getFloat64(off, true),
        x: new Float32Array(buf, o, P),
        y: new Float32Array(buf, o + 4 * P, P),
        phi: new Float32Array(buf, o + 8 * P, P),
        speed: new Float32Array(buf, o + 12 * P, P),
        frag: new Int32Array(buf, o + 16 * P, P),
        mask: new Uint8Array(buf, o + 20 * P, maskBytes),
      });
      off = a8(o + 20 * P + maskBytes);
    }
    const energy = [];
    for (let e = 0; e < E; ++e, off += 80) {
      const g = (k) => dv.getFloat64(off + 8 * k, true);
      const s = { time: g(0), K: g(1), U_beams: g(2), U_contacts: g(3), E_R: g(4), E_diss: g(5), E_0: g(8),
                  broken: u32(off + 72) };
      s.error = s.E_0 - (s.K + s.U_beams + s.U_contacts + s.E_R + s.E_diss);
      energy.push(s);
    }
    if (off !== buf.byteLength) throw new Error("the frames file has " + (buf.byteLength - off) + " bytes too many");
    if (F === 0) throw new Error("the frames file holds no frame");
    return { meta, P, V, B, body, vbeg, refx, refy, beams, walls, frames, energy };
  }

  // ---- colours, as in the pictures of a run and the movie (src/io/picture.cpp) ----
  const PALETTE = ["#4E79A7", "#F28E2B", "#E15759", "#59A14F", "#B07AA1", "#EDC948", "#76B7B2", "#FF9DA7",
                   "#9C755F", "#BCBD22", "#604E97", "#882D17"];
  const SINGLE = "#D9D9D9", OUTLINE = "#3C3C3C", BEAM = "rgba(20,20,20,0.9)";
  const WALL = "#4F555B", WALL_HATCH = "#9AA1A8", WALL_EDGE = "#1E2226";  // rigid walls: band, hatching, line
  const VIRIDIS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141], [39, 173, 129],
                   [92, 200, 99], [170, 220, 50], [253, 231, 37]];
  function grey(id) {
    const f = (id * 0.6180339887498949) % 1;
    const g = Math.round(255 * (0.48 + 0.26 * f));
    return "rgb(" + g + "," + g + "," + g + ")";
  }
  function viridis(u) {
    u = Math.min(1, Math.max(0, u)) * (VIRIDIS.length - 1);
    const i = Math.min(VIRIDIS.length - 2, Math.floor(u)), w = u - i;
    const c = VIRIDIS[i].map((a, k) => Math.round(a + w * (VIRIDIS[i + 1][k] - a)));
    return "rgb(" + c[0] + "," + c[1] + "," + c[2] + ")";
  }
  const SPEED_STEPS = 64;
  const SPEED_COLOURS = Array.from({ length: SPEED_STEPS }, (_, k) => viridis(k / (SPEED_STEPS - 1)));

  // Colour slots that follow the fragments through time, as the movie's and final.png's
  // (colour_slots in src/io/frames.cpp; docs/VIEWER.md, "Colours"): fr.slot[k] is the slot of
  // polygon k's fragment in frame fr, -1 without one. Slots 0 and 1 are the discs': in every
  // frame, the fragment of disc A (body 0) with the most polygons holds slot 0, that of disc B
  // slot 1 (ties: the one that holds it already, then the lowest polygon index), and the
  // fragment it takes the slot from gets its slot in exchange (claimDiscSlots). Fragments only
  // split. Frame 0: after the discs', the fragments, ordered by the lowest body of their
  // polygons, then by their lowest polygon index, get slots 2, 3, ... Frame t > 0: a fragment's
  // parent is the fragment of frame t-1 that held its lowest polygon; of one parent's children
  // the one with the most polygons (ties: the lowest polygon index) keeps the parent's slot,
  // every other child (and a fragment whose lowest polygon had none) gets the next unused slot,
  // in the order of lowest polygon indices.
  function claimDiscSlots(frags) {  // frags in the order of their lowest polygon
    for (let b = 0; b < 2; ++b) {
      let best = null;
      for (const g of frags) {
        if (g.body !== b) continue;
        if (!best || g.count > best.count || (g.count === best.count && g.slot === b && best.slot !== b)) best = g;
      }
      if (!best || best.slot === b) continue;
      const holder = frags.find((g) => g.slot === b);
      if (holder) holder.slot = best.slot;
      best.slot = b;
    }
  }
  function colourSlots(D) {
    let next = 2, prev = null;
    for (const fr of D.frames) {
      const frags = [], byId = new Map();  // frags in the order of their lowest polygon
      for (let k = 0; k < D.P; ++k) {
        const id = fr.frag[k];
        if (id < 0) continue;
        let g = byId.get(id);
        if (!g) { g = { first: k, count: 0, body: D.body[k], parent: -1, slot: -1 }; byId.set(id, g); frags.push(g); }
        ++g.count;
        g.body = Math.min(g.body, D.body[k]);
      }
      if (!prev) {
        claimDiscSlots(frags);
        frags.slice().sort((a, b) => a.body - b.body || a.first - b.first).forEach((g) => { if (g.slot < 0) g.slot = next++; });
      } else {
        const heir = new Map();
        for (const g of frags) {
          g.parent = prev[g.first];
          if (g.parent < 0) continue;
          const h = heir.get(g.parent);
          if (!h || h.count < g.count) heir.set(g.parent, g);
        }
        for (const g of frags) g.slot = g.parent >= 0 && heir.get(g.parent) === g ? g.parent : next++;
        claimDiscSlots(frags);
      }
      const slot = new Int32Array(D.P).fill(-1);
      for (let k = 0; k < D.P; ++k) if (fr.frag[k] >= 0) slot[k] = byId.get(fr.frag[k]).slot;
      fr.slot = slot;
      prev = slot;
    }
  }

  // ---- set-up ----
  const D = parseFrames(decodeBase64($("frames").textContent));
  const nF = D.frames.length;
  // Fragment sizes per frame (polygon counts), for the palette and the box.
  for (const fr of D.frames) {
    const size = new Map();
    for (let k = 0; k < D.P; ++k) size.set(fr.frag[k], (size.get(fr.frag[k]) || 0) + 1);
    fr.size = size;
    fr.fragments = [...size.keys()].filter((id) => id >= 0).length;
  }
  colourSlots(D);
  // The polygons' size: largest reference radius and mean area.
  let rmax = 0, area = 0;
  for (let k = 0; k < D.P; ++k) {
    let a2 = 0;
    for (let v = D.vbeg[k]; v < D.vbeg[k + 1]; ++v) {
      rmax = Math.max(rmax, Math.hypot(D.refx[v], D.refy[v]));
      const w = v + 1 < D.vbeg[k + 1] ? v + 1 : D.vbeg[k];
      a2 += D.refx[v] * D.refy[w] - D.refx[w] * D.refy[v];
    }
    area += Math.abs(a2) / 2;
  }
  const polySize = D.P > 0 ? Math.sqrt(area / D.P) : 1;
  // The view of each frame, as the movie computes it (src/io/movie.cpp, frame_views): the
  // box of the centroids of the polygons in pieces, fragments of at least max(2, P / 200)
  // polygons (all polygons when there is none), padded by the largest polygon radius;
  // "follow": its union over the frames up to this one (the view grows with the collision,
  // never jumps in); "whole run": the union over all frames. With walls: that box grown to
  // hold a little of each wall (withWalls), and the union of those over the frames so far.
  // Grown by 8%, widened to the aspect ratio of the whole run's view (height / width first
  // widened into 0.5 .. 1.25), plus a 4% margin.
  // withWalls is view_with_walls of src/io/frames.cpp: each wall's foot, the point of its
  // line nearest the box's centre, then each foot moved 5% of the larger side of the box so
  // grown into its wall: the line and a band of the wall are in view.
  function withWalls(box) {
    if (!D.walls.length) return box;
    const b = box.slice(), cx = (box[0] + box[2]) / 2, cy = (box[1] + box[3]) / 2, feet = [];
    const add = (x, y) => { b[0] = Math.min(b[0], x); b[1] = Math.min(b[1], y); b[2] = Math.max(b[2], x); b[3] = Math.max(b[3], y); };
    for (const [px, py, wx, wy] of D.walls) {
      const len = Math.hypot(wx, wy);
      if (!isFinite(px) || !isFinite(py) || !isFinite(len) || !(len > 0)) continue;
      const nx = wx / len, ny = wy / len, d = nx * (cx - px) + ny * (cy - py);
      feet.push([cx - d * nx, cy - d * ny, nx, ny]);
      add(cx - d * nx, cy - d * ny);
    }
    const depth = 0.05 * Math.max(b[2] - b[0], b[3] - b[1]);
    for (const [qx, qy, nx, ny] of feet) add(qx - depth * nx, qy - depth * ny);
    return isFinite(b[2] - b[0]) && isFinite(b[3] - b[1]) ? b : box;
  }
  const views = [];
  const piece = Math.max(2, Math.floor(D.P / 200));
  {
    let cum = null, cumWalls = null;  // the pieces seen so far; with the walls (grown from cum, never from itself)
    for (const fr of D.frames) {
      let b = null;
      for (const pieces of [true, false]) {
        for (let k = 0; k < D.P; ++k) {
          if (pieces && !(fr.frag[k] >= 0 && fr.size.get(fr.frag[k]) >= piece)) continue;
          const x = fr.x[k], y = fr.y[k];
          if (!isFinite(x) || !isFinite(y)) continue;
          if (!b) b = [x - rmax, y - rmax, x + rmax, y + rmax];
          b[0] = Math.min(b[0], x - rmax); b[1] = Math.min(b[1], y - rmax);
          b[2] = Math.max(b[2], x + rmax); b[3] = Math.max(b[3], y + rmax);
        }
        if (b) break;
      }
      if (b) cum = cum ? [Math.min(cum[0], b[0]), Math.min(cum[1], b[1]), Math.max(cum[2], b[2]), Math.max(cum[3], b[3])] : b;
      let v = cum ? cum.slice() : [-1, -1, 1, 1];
      if (D.walls.length) {
        const b = withWalls(v);
        cumWalls = cumWalls ? [Math.min(cumWalls[0], b[0]), Math.min(cumWalls[1], b[1]), Math.max(cumWalls[2], b[2]),
                               Math.max(cumWalls[3], b[3])] : b;
        v = cumWalls.slice();
      }
      const g = 0.08 * Math.max(v[2] - v[0], v[3] - v[1], 1e-9);
      views.push([v[0] - g, v[1] - g, v[2] + g, v[3] + g]);
    }
    const last = views[views.length - 1];
    const aspect = Math.min(1.25, Math.max(0.5, (last[3] - last[1]) / (last[2] - last[0])));
    for (const v of views) {
      const w = v[2] - v[0], h = v[3] - v[1], cx = (v[0] + v[2]) / 2, cy = (v[1] + v[3]) / 2;
      const W = Math.max(w, h / aspect), H = W * aspect;
      const m = 0.04 * Math.max(W, H);
      v.splice(0, 4, cx - W / 2 - m, cy - H / 2 - m, cx + W / 2 + m, cy + H / 2 + m);
    }
  }
  const wholeView = views[views.length - 1];
  // Speed scale: 0 .. the 99.5th percentile of every speed of the run.
  const speeds = new Float32Array(nF * D.P);
  D.frames.forEach((fr, f) => speeds.set(fr.speed, f * D.P));
  speeds.sort();
  const vmax = Math.max(speeds.length ? speeds[Math.min(speeds.length - 1, Math.floor(0.995 * speeds.length))] : 1, 1e-9);

  const state = { frame: 0, color: "fragment", beams: true, playing: false, fps: 10, view: "follow" };

  // ---- drawing the world ----
  const world = $("world"), wctx = world.getContext("2d");
  function fitCanvas(canvas, cssHeight) {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(200, canvas.parentElement.clientWidth || 800);
    canvas.style.height = cssHeight + "px";
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(cssHeight * dpr);
    return { w, h: cssHeight, dpr };
  }
  let worldSize = null;
  function layoutWorld() {
    const w = Math.max(200, world.parentElement.clientWidth || 800);
    const [x0, y0, x1, y1] = wholeView;
    const h = Math.min(Math.round(w * (y1 - y0) / (x1 - x0)), Math.max(240, Math.round(0.68 * (window.innerHeight || 800))));
    worldSize = fitCanvas(world, h);
  }
  function drawWorld() {
    const fr = D.frames[state.frame];
    const { w, h, dpr } = worldSize;
    const [x0, y0, x1, y1] = state.view === "whole" ? wholeView : views[state.frame];
    const scale = Math.min(w / (x1 - x0), h / (y1 - y0));
    const ox = 0.5 * (w - scale * (x1 - x0)), oy = 0.5 * (h - scale * (y1 - y0));
    const X = (x) => ox + (x - x0) * scale, Y = (y) => oy + (y1 - y) * scale;
    const c = wctx;
    c.setTransform(dpr, 0, 0, dpr, 0, 0);
    c.fillStyle = "#fff";
    c.fillRect(0, 0, w, h);
    drawWalls(c, w, h, X(0), Y(0), scale);
    const paths = new Array(D.P);
    for (let k = 0; k < D.P; ++k) {
      const cs = Math.cos(fr.phi[k]), sn = Math.sin(fr.phi[k]), cx = fr.x[k], cy = fr.y[k];
      const p = new Path2D();
      for (let v = D.vbeg[k]; v < D.vbeg[k + 1]; ++v) {
        const px = X(cx + cs * D.refx[v] - sn * D.refy[v]), py = Y(cy + sn * D.refx[v] + cs * D.refy[v]);
        if (v === D.vbeg[k]) p.moveTo(px, py); else p.lineTo(px, py);
      }
      p.closePath();
      paths[k] = p;
      let col;
      if (state.color === "speed") {
        col = SPEED_COLOURS[Math.min(SPEED_STEPS - 1, Math.max(0, Math.round((fr.speed[k] / vmax) * (SPEED_STEPS - 1))))];
      } else {
        // The slot picks the colour; the mass rank (the id) only whether it is a palette
        // colour (the twelve heaviest) or a grey, as the movie does.
        const id = fr.frag[k], slot = fr.slot[k];
        if (id < 0 || slot < 0 || fr.size.get(id) <= 1) col = SINGLE;
        // Slots 0 and 1 (the discs) own the first two colours; later slots cycle through the
        // others, as in the movie (fragment_colour in src/io/picture.cpp).
        else col = id < PALETTE.length ? PALETTE[slot < 2 ? slot : 2 + (slot - 2) % (PALETTE.length - 2)] : grey(slot);
      }
      c.fillStyle = col;
      c.fill(p);
    }
    const polyPx = polySize * scale;
    c.lineJoin = "round";
    c.lineWidth = Math.min(2, Math.max(0.25, 0.035 * polyPx));
    c.strokeStyle = OUTLINE;
    for (const p of paths) c.stroke(p);
    if (state.beams) {
      c.beginPath();
      for (let b = 0; b < D.B; ++b) {
        if (!((fr.mask[b >> 3] >> (b & 7)) & 1)) continue;
        const i = D.beams[2 * b], j = D.beams[2 * b + 1];
        c.moveTo(X(fr.x[i]), Y(fr.y[i]));
        c.lineTo(X(fr.x[j]), Y(fr.y[j]));
      }
      c.lineCap = "round";
      c.lineWidth = Math.max(0.3, 0.04 * polyPx);
      c.strokeStyle = BEAM;
      c.stroke();
    }
    // Scale bar (lower left) and, by speed, the colour bar (lower right).
    const target = 0.2 * (w / scale);
    const p10 = Math.pow(10, Math.floor(Math.log10(target)));
    const len = [5, 2, 1].map((m) => m * p10).find((l) => l <= target) || p10;
    c.font = "12px sans-serif";
    c.textBaseline = "middle";
    const label = len >= 100 ? len / 100 + " m" : len >= 1 ? len + " cm" : len * 10 + " mm";
    if (D.walls.length) {  // a white plate where a wall may lie under the bar
      c.fillStyle = "rgba(255,255,255,0.88)";
      c.fillRect(6, h - 27, len * scale + 18 + c.measureText(label).width, 22);
    }
    c.fillStyle = "#202020";
    c.fillRect(12, h - 18, len * scale, 3);
    c.fillText(label, 18 + len * scale, h - 16);
    if (state.color === "speed") {
      const bw = Math.min(220, 0.3 * w), bx = w - bw - 70, by = h - 22;
      if (D.walls.length) {
        c.fillStyle = "rgba(255,255,255,0.88)";
        c.fillRect(bx - 16, by - 6, w - bx + 14, 22);
      }
      const grad = c.createLinearGradient(bx, 0, bx + bw, 0);
      VIRIDIS.forEach((v, k) => grad.addColorStop(k / (VIRIDIS.length - 1), "rgb(" + v.join(",") + ")"));
      c.fillStyle = grad;
      c.fillRect(bx, by, bw, 10);
      c.fillStyle = "#202020";
      c.textAlign = "right";
      c.fillText("0", bx - 4, by + 5);
      c.textAlign = "left";
      c.fillText(fmt(vmax, 3) + " cm/s", bx + bw + 4, by + 5);
    }
    c.textAlign = "left";
  }

  // The walls, as in the pictures of a run (draw_walls in src/io/picture.cpp): each the part of
  // the canvas on the wall's side of its line, filled dark, hatched at 45 degrees to the line,
  // the line drawn on its edge. (ox, oy): the canvas point of world (0, 0); scale in px/cm.
  function drawWalls(c, w, h, ox, oy, scale) {
    const gap = Math.max(6, w / 110);
    for (const [wx0, wy0, wnx, wny] of D.walls) {
      const len = Math.hypot(wnx, wny);
      if (!isFinite(wx0) || !isFinite(wy0) || !isFinite(len) || !(len > 0)) continue;
      const px = ox + wx0 * scale, py = oy - wy0 * scale, nx = wnx / len, ny = -wny / len, tx = -ny, ty = nx;
      const depth = (x, y) => -(nx * (x - px) + ny * (y - py));  // > 0 inside the wall
      const corners = [[0, 0], [w, 0], [w, h], [0, h]], band = [];
      corners.forEach((a, i) => {
        const b = corners[(i + 1) % 4], da = depth(a[0], a[1]), db = depth(b[0], b[1]);
        if (da >= 0) band.push(a);
        if ((da >= 0) !== (db >= 0)) { const u = da / (da - db); band.push([a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])]); }
      });
      if (band.length < 3) continue;
      const p = new Path2D();
      band.forEach((q, i) => (i ? p.lineTo(q[0], q[1]) : p.moveTo(q[0], q[1])));
      p.closePath();
      c.fillStyle = WALL;
      c.fill(p);
      // Hatching along (t - n) / sqrt 2, gap apart across m = (t + n) / sqrt 2, from the wall's point.
      const r = Math.SQRT1_2, hx = (tx - nx) * r, hy = (ty - ny) * r, mx = (tx + nx) * r, my = (ty + ny) * r;
      let m0 = Infinity, m1 = -Infinity, h0 = Infinity, h1 = -Infinity;
      for (const [x, y] of band) {
        const qm = mx * (x - px) + my * (y - py), qh = hx * (x - px) + hy * (y - py);
        m0 = Math.min(m0, qm); m1 = Math.max(m1, qm); h0 = Math.min(h0, qh); h1 = Math.max(h1, qh);
      }
      c.save();
      c.clip(p);
      c.beginPath();
      for (let k = Math.ceil(m0 / gap); k * gap <= m1; ++k) {
        const qx = px + k * gap * mx, qy = py + k * gap * my;
        c.moveTo(qx + (h0 - 1) * hx, qy + (h0 - 1) * hy);
        c.lineTo(qx + (h1 + 1) * hx, qy + (h1 + 1) * hy);
      }
      c.lineCap = "butt";
      c.lineWidth = Math.max(1, 0.12 * gap);
      c.strokeStyle = WALL_HATCH;
      c.stroke();
      c.restore();
      // The line, through the foot of the canvas centre, long enough to cross it.
      const diag = Math.hypot(w, h), dc = depth(w / 2, h / 2);
      if (Math.abs(dc) <= diag) {
        const fx = w / 2 + dc * nx, fy = h / 2 + dc * ny;
        c.beginPath();
        c.moveTo(fx - diag * tx, fy - diag * ty);
        c.lineTo(fx + diag * tx, fy + diag * ty);
        c.lineWidth = Math.min(4, Math.max(1.5, 0.0022 * w));
        c.strokeStyle = WALL_EDGE;
        c.stroke();
      }
    }
  }

  // ---- the energy ledger ----
  const TERMS = [["K", "#4E79A7"], ["U_beams", "#F28E2B"], ["U_contacts", "#E15759"], ["E_R", "#59A14F"],
                 ["E_diss", "#B07AA1"]];
  const plot = $("energy"), pctx = plot.getContext("2d");
  let plotSize = null;
  const tEnd = Math.max(D.energy.length ? D.energy[D.energy.length - 1].time : 0, D.frames[nF - 1].time, 1e-300);
  const E0 = D.energy.length ? D.energy[0].E_0 || 1 : 1;
  let ymax = 1;
  for (const s of D.energy) for (const [t] of TERMS) ymax = Math.max(ymax, s[t] / E0);
  const PL = 52, PR = 14, PT = 12, PB = 30;
  function drawPlot() {
    const { w, h, dpr } = plotSize;
    const c = pctx;
    c.setTransform(dpr, 0, 0, dpr, 0, 0);
    c.fillStyle = "#fff";
    c.fillRect(0, 0, w, h);
    const X = (t) => PL + (t / tEnd) * (w - PL - PR), Y = (e) => PT + (1 - e / ymax) * (h - PT - PB);
    c.strokeStyle = "#e4e4e4";
    c.fillStyle = "#444";
    c.lineWidth = 1;
    c.font = "11px sans-serif";
    c.textAlign = "right";
    c.textBaseline = "middle";
    for (let e = 0; e <= ymax + 1e-9; e += 0.25) {
      c.beginPath(); c.moveTo(PL, Y(e)); c.lineTo(w - PR, Y(e)); c.stroke();
      c.fillText(e.toFixed(2), PL - 6, Y(e));
    }
    c.textAlign = "center";
    c.textBaseline = "top";
    const tUnit = tEnd < 2e-3 ? [1e-6, "\u00b5s"] : tEnd < 2 ? [1e-3, "ms"] : [1, "s"];
    const step = niceStep(tEnd / tUnit[0] / 6) * tUnit[0];
    for (let t = 0; t <= tEnd * (1 + 1e-9); t += step) c.fillText(fmt(t / tUnit[0], 3), X(t), h - PB + 5);
    c.fillText("time (" + tUnit[1] + ")", w / 2, h - 13);
    c.save();
    c.translate(12, PT + (h - PT - PB) / 2);
    c.rotate(-Math.PI / 2);
    c.fillText("energy / E_0", 0, -6);
    c.restore();
    c.lineWidth = 1.6;
    for (const [t, col] of TERMS) {
      c.strokeStyle = col;
      c.beginPath();
      D.energy.forEach((s, i) => (i ? c.lineTo : c.moveTo).call(c, X(s.time), Y(s[t] / E0)));
      c.stroke();
    }
    const tc = D.frames[state.frame].time;
    c.strokeStyle = "#202020";
    c.lineWidth = 1;
    c.setLineDash([4, 3]);
    c.beginPath(); c.moveTo(X(tc), PT); c.lineTo(X(tc), h - PB); c.stroke();
    c.setLineDash([]);
  }
  function niceStep(x) {
    const p = Math.pow(10, Math.floor(Math.log10(x)));
    return [1, 2, 5, 10].map((m) => m * p).find((s) => s >= x) || 10 * p;
  }
  function fmt(x, digits) { return Number(x.toPrecision(digits)).toString(); }
  function sampleAt(t) {
    let best = null;
    for (const s of D.energy) if (best === null || Math.abs(s.time - t) < Math.abs(best.time - t)) best = s;
    return best;
  }

  // ---- controls ----
  const slider = $("slider"), playBtn = $("play");
  slider.max = String(nF - 1);
  function timeText(t) {
    if (t === 0) return "0 s";
    if (t < 1e-3) return fmt(t * 1e6, 4) + " \u00b5s";
    if (t < 1) return fmt(t * 1e3, 4) + " ms";
    return fmt(t, 4) + " s";
  }
  function show(frame) {
    state.frame = Math.min(nF - 1, Math.max(0, frame | 0));
    slider.value = String(state.frame);
    const fr = D.frames[state.frame];
    drawWorld();
    drawPlot();
    const wave = D.meta.wave_time > 0 ? " (" + (fr.time / D.meta.wave_time).toFixed(2) + " \u00d7 2R/c)" : "";
    $("readout").textContent = "t = " + timeText(fr.time) + wave + " \u00b7 frame " + (state.frame + 1) + " / " + nF;
    const s = sampleAt(fr.time);
    $("frameinfo").textContent = fr.fragments + " fragments" + (s ? " \u00b7 " + s.broken + " beams broken" : "");
    if (s) {
      $("ledger").innerHTML = TERMS.map(([t, col]) => "<span><i style=\"background:" + col + "\"></i>" + t + " " +
        (s[t] / E0).toFixed(4) + "</span>").join("") + "<span>error " + (s.error / E0).toExponential(2) +
        " E_0 (at t = " + timeText(s.time) + ")</span>";
    }
    document.title = (D.meta.title || "fragsim run") + " \u2014 frame " + (state.frame + 1) + " of " + nF;
    document.body.dataset.frame = String(state.frame);
    document.body.dataset.slots = fr.slot.join(",");  // the colour slots per polygon (the headless test reads them)
    document.body.dataset.frames = String(nF);
    document.body.dataset.walls = String(D.walls.length);
    document.body.dataset.state = "ready";
  }
  function writeHash() {
    const h = "#frame=" + state.frame + (state.color !== "fragment" ? "&color=" + state.color : "") + (state.beams ? "" : "&beams=0") +
      (state.view !== "follow" ? "&view=" + state.view : "");
    try { history.replaceState(null, "", h); } catch (e) { /* file:// in some browsers */ }
  }
  function readHash() {
    const q = new URLSearchParams(location.hash.replace(/^#/, ""));
    let frame = state.frame;
    if (q.has("frame")) {
      const k = parseInt(q.get("frame"), 10);
      if (!isNaN(k)) frame = k < 0 ? nF + k : k;
    } else if (q.has("t")) {
      const u = parseFloat(q.get("t"));
      if (!isNaN(u)) {
        const t = D.frames[0].time + u * (D.frames[nF - 1].time - D.frames[0].time);
        let best = 0;
        D.frames.forEach((fr, k) => { if (Math.abs(fr.time - t) < Math.abs(D.frames[best].time - t)) best = k; });
        frame = best;
      }
    }
    if (q.has("color")) state.color = q.get("color") === "speed" ? "speed" : "fragment";
    if (q.has("beams")) state.beams = q.get("beams") !== "0";
    if (q.has("view")) state.view = q.get("view") === "whole" ? "whole" : "follow";
    $("view").value = state.view;
    $("color").value = state.color;
    $("beams").checked = state.beams;
    show(frame);
  }
  let timer = null;
  function setPlaying(on) {
    state.playing = on;
    playBtn.innerHTML = on ? "&#10074;&#10074; Pause" : "&#9654; Play";
    if (timer) clearInterval(timer);
    timer = null;
    if (on) {
      if (state.frame >= nF - 1) show(0);
      timer = setInterval(() => {
        if (state.frame >= nF - 1) { setPlaying(false); writeHash(); return; }
        show(state.frame + 1);
      }, 1000 / state.fps);
    }
  }
  playBtn.addEventListener("click", () => { setPlaying(!state.playing); if (!state.playing) writeHash(); });
  slider.addEventListener("input", () => { show(parseInt(slider.value, 10)); writeHash(); });
  $("color").addEventListener("change", (e) => { state.color = e.target.value; show(state.frame); writeHash(); });
  $("view").addEventListener("change", (e) => { state.view = e.target.value; show(state.frame); writeHash(); });
  $("beams").addEventListener("change", (e) => { state.beams = e.target.checked; show(state.frame); writeHash(); });
  $("fps").addEventListener("change", (e) => { state.fps = parseFloat(e.target.value); if (state.playing) setPlaying(true); });
  plot.addEventListener("click", (e) => {
    const r = plot.getBoundingClientRect();
    const t = ((e.clientX - r.left) - PL) / (r.width - PL - PR) * tEnd;
    let best = 0;
    D.frames.forEach((fr, k) => { if (Math.abs(fr.time - t) < Math.abs(D.frames[best].time - t)) best = k; });
    show(best);
    writeHash();
  });
  document.addEventListener("keydown", (e) => {
    if (e.target.tagName === "SELECT" || e.target.tagName === "INPUT" && e.target.type !== "range") return;
    if (e.key === " ") { e.preventDefault(); setPlaying(!state.playing); }
    else if (e.key === "ArrowRight") show(state.frame + 1);
    else if (e.key === "ArrowLeft") show(state.frame - 1);
  });
  window.addEventListener("hashchange", readHash);
  window.addEventListener("resize", () => { layoutWorld(); plotSize = fitCanvas(plot, 230); show(state.frame); });

  layoutWorld();
  plotSize = fitCanvas(plot, 230);
  readHash();
})();
