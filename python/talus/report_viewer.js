// The assembly viewer of a Talus report (talus.report inlines this file into the page). Plain JavaScript
// on two canvases, no library: the data is the JSON of the page's #talus-data element (talus/report_data.py
// says what it holds). A slider steps over the snapshots (#snapshot=K in the address opens snapshot K);
// the particles are coloured by generation or by mean stress, with force chains, broken particles and
// trajectories on demand, and the current snapshot's point is marked on the sin(phi) / axial strain curve.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("talus-data").textContent);
  const frames = data.snapshots;
  const el = (id) => document.getElementById(id);
  const slider = el("slider"), canvas = el("assembly"), curve = el("curve");
  const LOADING = new Set(["shear", "compression"]);
  const GENERATION = ["#d9cbb0", "#f28e2b", "#e15759", "#b07aa1", "#59a14f", "#4e79a7", "#9c755f"];
  const BOUNDARY = "#8f8f8f";
  // A perceptually even ramp (the stops of viridis) for the mean stress, 0 to the 98th percentile.
  const RAMP = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const state = { index: 0, drawn: { particles: 0, contacts: 0, trajectories: 0 } };
  window.talusViewer = state;

  function ramp(t) {
    t = Math.min(Math.max(t, 0), 1) * (RAMP.length - 1);
    const k = Math.min(Math.floor(t), RAMP.length - 2), f = t - k;
    const c = RAMP[k].map((v, i) => Math.round(v + f * (RAMP[k + 1][i] - v)));
    return "rgb(" + c.join(",") + ")";
  }
  const loading = (f) => LOADING.has(f.stage);

  // The view: the bounds of every snapshot of the current one's phase (before or in the loading stage),
  // so that the picture stays put while the slider moves within a phase.
  const bounds = [null, null];
  frames.forEach((f) => {
    const b = bounds[loading(f) ? 1 : 0] || (bounds[loading(f) ? 1 : 0] = [Infinity, Infinity, -Infinity, -Infinity]);
    f.poly.forEach((p) => {
      for (let k = 0; k < p.length; k += 2) {
        b[0] = Math.min(b[0], p[k]); b[1] = Math.min(b[1], p[k + 1]);
        b[2] = Math.max(b[2], p[k]); b[3] = Math.max(b[3], p[k + 1]);
      }
    });
  });
  function transform(f) {
    const b = bounds[loading(f) ? 1 : 0] || bounds[0] || bounds[1];
    const pad = 12, w = canvas.width - 2 * pad, h = canvas.height - 2 * pad;
    const s = Math.min(w / Math.max(b[2] - b[0], 1), h / Math.max(b[3] - b[1], 1));
    const ox = pad + (w - s * (b[2] - b[0])) / 2, oy = pad + (h - s * (b[3] - b[1])) / 2;
    return { x: (x) => ox + s * (x - b[0]), y: (y) => canvas.height - (oy + s * (y - b[1])) };
  }

  // Centroids by id over the snapshots, for the trajectories: id -> [[frame index, x, y], ...].
  const paths = new Map();
  frames.forEach((f, k) => {
    f.id.forEach((id, i) => {
      if (!paths.has(id)) paths.set(id, []);
      paths.get(id).push([k, f.c[2 * i], f.c[2 * i + 1]]);
    });
  });

  function fill(f, i, mode) {
    if (f.boundary[i]) return BOUNDARY;
    if (mode === "stress") {
      const s = f.stress[i];
      return s === null || !data.stress_max ? "#ddd" : ramp(s / data.stress_max);
    }
    if (mode === "none") return "#e8e2d6";
    return GENERATION[Math.min(f.gen[i], GENERATION.length - 1)];
  }

  function drawAssembly(k) {
    const f = frames[k], ctx = canvas.getContext("2d"), T = transform(f);
    const mode = el("colour").value, showBroken = el("broken").checked;
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.lineJoin = "round";
    f.poly.forEach((p, i) => {
      ctx.beginPath();
      ctx.moveTo(T.x(p[0]), T.y(p[1]));
      for (let j = 2; j < p.length; j += 2) ctx.lineTo(T.x(p[j]), T.y(p[j + 1]));
      ctx.closePath();
      ctx.fillStyle = fill(f, i, mode);
      ctx.fill();
      const broken = showBroken && f.gen[i] > 0;
      ctx.strokeStyle = broken ? "#b00020" : "#555";
      ctx.lineWidth = broken ? 1.6 : 0.5;
      ctx.stroke();
    });
    state.drawn.particles = f.poly.length;
    state.drawn.contacts = 0;
    if (el("chains").checked && f.force.length) {
      const fmax = Math.max(...f.force.map((v) => v || 0));
      ctx.strokeStyle = "rgba(20, 20, 40, 0.85)";
      ctx.lineCap = "round";
      f.force.forEach((v, i) => {
        if (!(v > 0) || !(fmax > 0)) return;
        const s = f.seg;
        ctx.lineWidth = 0.4 + 4.6 * (v / fmax);
        ctx.beginPath();
        ctx.moveTo(T.x(s[4 * i]), T.y(s[4 * i + 1]));
        ctx.lineTo(T.x(s[4 * i + 2]), T.y(s[4 * i + 3]));
        ctx.stroke();
        state.drawn.contacts += 1;
      });
    }
    state.drawn.trajectories = 0;
    if (el("trajectories").checked) {
      // From the first snapshot of the current one's phase to the current one.
      let start = k;
      while (start > 0 && loading(frames[start - 1]) === loading(f)) start -= 1;
      ctx.strokeStyle = "rgba(120, 0, 30, 0.9)";
      ctx.lineWidth = 1.1;
      f.id.forEach((id) => {
        const pts = paths.get(id).filter((q) => q[0] >= start && q[0] <= k);
        if (pts.length < 2) return;
        ctx.beginPath();
        ctx.moveTo(T.x(pts[0][1]), T.y(pts[0][2]));
        pts.slice(1).forEach((q) => ctx.lineTo(T.x(q[1]), T.y(q[2])));
        ctx.stroke();
        state.drawn.trajectories += 1;
      });
    }
  }

  // sin(phi) against axial strain over the loading stage, the peak and the current snapshot's point.
  function drawCurve(k) {
    const ctx = curve.getContext("2d"), c = data.curve, f = frames[k];
    const L = 56, R = 14, Tp = 16, B = 42, w = curve.width - L - R, h = curve.height - Tp - B;
    ctx.clearRect(0, 0, curve.width, curve.height);
    ctx.fillStyle = "#333";
    ctx.font = "12px sans-serif";
    if (!c) {
      ctx.fillText("no loading stage in history.csv", L, Tp + h / 2);
      return;
    }
    const pts = c.axial_strain.map((e, i) => [e, c.sin_phi[i]]).filter((p) => p[0] !== null && p[1] !== null);
    if (!pts.length) {
      ctx.fillText("no sin(phi) in the loading stage", L, Tp + h / 2);
      return;
    }
    const xmax = Math.max(...pts.map((p) => p[0]), 1e-6);
    const ymin = Math.min(0, ...pts.map((p) => p[1])), ymax = Math.max(...pts.map((p) => p[1])) * 1.08 || 1;
    const X = (e) => L + (w * e) / xmax, Y = (s) => Tp + h - (h * (s - ymin)) / (ymax - ymin);
    ctx.strokeStyle = "#999";
    ctx.lineWidth = 1;
    ctx.strokeRect(L, Tp, w, h);
    ctx.textAlign = "center";
    for (let j = 0; j <= 4; j++) {
      const e = (xmax * j) / 4;
      ctx.fillText((100 * e).toFixed(1), X(e), Tp + h + 16);
      const s = ymin + ((ymax - ymin) * j) / 4;
      ctx.textAlign = "right";
      ctx.fillText(s.toFixed(2), L - 6, Y(s) + 4);
      ctx.textAlign = "center";
    }
    ctx.fillText("axial strain (%)", L + w / 2, curve.height - 6);
    ctx.save();
    ctx.translate(14, Tp + h / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.fillText("sin \u03c6", 0, 0);
    ctx.restore();
    ctx.strokeStyle = "#1f5fa8";
    ctx.lineWidth = 1.6;
    ctx.beginPath();
    pts.forEach((p, i) => (i ? ctx.lineTo(X(p[0]), Y(p[1])) : ctx.moveTo(X(p[0]), Y(p[1]))));
    ctx.stroke();
    const pk = data.peak;
    if (pk && pk.axial_strain !== null && pk.phi_max_deg !== null) {
      const sp = Math.sin((pk.phi_max_deg * Math.PI) / 180);
      ctx.strokeStyle = "#1f5fa8";
      ctx.beginPath();
      ctx.arc(X(pk.axial_strain), Y(sp), 5, 0, 2 * Math.PI);
      ctx.stroke();
    }
    if (loading(f) && f.axial_strain !== null && f.sin_phi !== null) {
      ctx.fillStyle = "#d0021b";
      ctx.beginPath();
      ctx.arc(X(f.axial_strain), Y(f.sin_phi), 5.5, 0, 2 * Math.PI);
      ctx.fill();
    } else {
      ctx.fillStyle = "#666";
      ctx.textAlign = "left";
      ctx.fillText("this snapshot is before the loading stage", L + 8, Tp + 16);
    }
  }

  function legend() {
    const mode = el("colour").value;
    let text = "";
    if (mode === "generation") {
      text = GENERATION.map((c, g) => '<span style="display:inline-block;width:12px;height:12px;background:' +
        c + ';border:1px solid #777"></span> ' + g + (g === GENERATION.length - 1 ? "+" : "")).join(" &nbsp;");
      text = "generation: " + text;
    } else if (mode === "stress" && data.stress_max) {
      const stops = RAMP.map((c) => "rgb(" + c.join(",") + ")").join(",");
      text = 'mean stress: 0 <span style="display:inline-block;width:160px;height:12px;vertical-align:middle;' +
        "background:linear-gradient(to right," + stops + ')"></span> ' + (data.stress_max / 1e6).toPrecision(3) + " MPa";
    }
    el("legend").innerHTML = text + (text ? "<br>" : "") +
      "grey: boundary particles; red outline: broken particles (fragments, generation &gt; 0); " +
      "blue circle: the peak; red dot: this snapshot";
  }

  function status(k) {
    const f = frames[k], frag = f.gen.filter((g) => g > 0).length;
    const parts = ["snapshot " + (k + 1) + " of " + frames.length];
    if (f.time_s !== null) parts.push("t = " + f.time_s.toPrecision(4) + " s");
    if (f.stage) parts.push(f.stage + (f.step !== null ? ", step " + f.step : ""));
    if (loading(f) && f.axial_strain !== null) parts.push("\u03b5a = " + (100 * f.axial_strain).toFixed(2) + " %");
    if (loading(f) && f.sin_phi !== null) parts.push("sin \u03c6 = " + f.sin_phi.toFixed(3));
    parts.push(f.poly.length + " particles (" + frag + " fragments)");
    el("status").textContent = parts.join(" \u00b7 ");
  }

  function show(k) {
    k = Math.min(Math.max(Math.round(k) || 0, 0), frames.length - 1);
    state.index = k;
    slider.value = String(k);
    drawAssembly(k);
    drawCurve(k);
    status(k);
  }

  function fromHash() {
    const m = /snapshot=(-?\d+)/.exec(window.location.hash);
    return m ? parseInt(m[1], 10) : 0;
  }

  slider.addEventListener("input", () => show(Number(slider.value)));
  ["colour", "chains", "broken", "trajectories"].forEach((id) =>
    el(id).addEventListener("change", () => { legend(); show(state.index); }));
  window.addEventListener("hashchange", () => show(fromHash()));
  let timer = null;
  el("play").addEventListener("click", () => {
    if (timer) {
      clearInterval(timer);
      timer = null;
      el("play").textContent = "play";
      return;
    }
    el("play").textContent = "pause";
    timer = setInterval(() => show(state.index + 1 < frames.length ? state.index + 1 : 0), 150);
  });
  legend();
  show(fromHash());
  state.ready = true;
})();
