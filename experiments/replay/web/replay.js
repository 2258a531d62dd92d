// cti mission replay: draws a closed-loop mission recorded by `cti simulate` from the data
// embedded in this page (experiments/replay/replay_data.hpp describes it). No network, no
// libraries. Four stacked canvases keep each frame cheap: the field and known threats
// (redrawn on zoom), the plans and detected pop-ups (redrawn when a plan takes over or a pop-up
// appears), the flown tracks (drawn incrementally while playing, decimated to a pixel), and the
// vehicles (redrawn every frame). What is stored is every sample; what is drawn is decimated.
(function () {
  'use strict';

  const $ = (id) => document.getElementById(id);

  function fail(message) {
    const box = $('error');
    box.hidden = false;
    box.textContent = 'This replay cannot be shown: ' + message;
    console.error('cti replay: ' + message);
  }

  // Any error past this point is shown on the page, not only in the console.
  window.addEventListener('error', (e) => fail(e.message));

  let D;
  try {
    D = JSON.parse($('cti-replay-data').textContent);
  } catch (e) {
    fail('its data does not parse (' + e.message + ')');
    return;
  }
  if (D.format !== 'cti-replay-1') {
    fail('its data is in format "' + D.format + '", this page reads cti-replay-1');
    return;
  }

  // ---------------------------------------------------------------- data
  const dt = D.control_period;
  const endTime = D.end_time;
  const q = D.quantum, ox = D.origin[0], oy = D.origin[1];
  const V = D.vehicles;
  const nV = V.length;
  const T = D.threats;
  const nT = T.x.length;
  // The colours every cti figure shares (cti/figures/palette.json), with an opacity.
  const P = D.palette;
  function tint(hex, a) {
    const n = parseInt(hex.slice(1), 16);
    return 'rgba(' + ((n >> 16) & 255) + ', ' + ((n >> 8) & 255) + ', ' + (n & 255) + ', ' + a + ')';
  }
  // A five-pointed star of outer radius r px at (X, Y), as the figures draw targets.
  function starPath(g, X, Y, r) {
    g.beginPath();
    for (let i = 0; i < 10; ++i) {
      const a = -Math.PI / 2 + i * Math.PI / 5, rr = i % 2 === 0 ? r : 0.45 * r;
      if (i === 0) g.moveTo(X + rr * Math.cos(a), Y + rr * Math.sin(a)); else g.lineTo(X + rr * Math.cos(a), Y + rr * Math.sin(a));
    }
    g.closePath();
  }

  // The track codec (track_codec.hpp): zigzag varints of second differences, in base64.
  function base64Bytes(text) {
    const bin = atob(text);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return bytes;
  }
  // Reads runs of points from `bytes`; each point goes to emit(k, X, Y) in quanta.
  function runReader(bytes) {
    let pos = 0;
    function next() {
      let z = 0, mult = 1, b;
      do {
        if (pos >= bytes.length) throw new Error('a track stream ends early');
        b = bytes[pos++];
        z += (b & 127) * mult;
        mult *= 128;
      } while (b & 128);
      return z % 2 === 0 ? z / 2 : -(z + 1) / 2;
    }
    return {
      run(n, emit) {
        let X0 = 0, Y0 = 0, X1 = 0, Y1 = 0;
        for (let k = 0; k < n; ++k) {
          const a = next(), b = next();
          let X, Y;
          if (k === 0) { X = a; Y = b; }
          else if (k === 1) { X = X1 + a; Y = Y1 + b; }
          else { X = 2 * X1 - X0 + a; Y = 2 * Y1 - Y0 + b; }
          X0 = X1; Y0 = Y1; X1 = X; Y1 = Y;
          emit(k, X, Y);
        }
      },
      rest: () => bytes.length - pos,
    };
  }

  // Flown tracks: per vehicle, its sample times and positions (world metres).
  const tracks = decodeTracks();
  function decodeTracks() {
    const reader = runReader(base64Bytes(D.tracks.data));
    const counts = new Array(nV).fill(0);
    for (const [v, , n] of D.tracks.runs) counts[v] += n;
    for (const [v] of D.tracks.off_tick) counts[v] += 1;
    const out = [];
    for (let v = 0; v < nV; ++v)
      out.push({ time: new Float64Array(counts[v]), x: new Float64Array(counts[v]), y: new Float64Array(counts[v]), n: 0 });
    for (const [v, first, n] of D.tracks.runs) {
      const t = out[v];
      reader.run(n, (k, X, Y) => {
        const i = t.n++;
        t.time[i] = (first + k) * dt;
        t.x[i] = ox + X * q;
        t.y[i] = oy + Y * q;
      });
    }
    for (const [v, time, X, Y] of D.tracks.off_tick) {
      const t = out[v], i = t.n++;
      t.time[i] = time;
      t.x[i] = ox + X * q;
      t.y[i] = oy + Y * q;
    }
    // Runs and off-tick samples in time order (an arrival comes last: usually nothing moves).
    for (const t of out) {
      let sorted = true;
      for (let i = 1; i < t.n && sorted; ++i) sorted = t.time[i - 1] <= t.time[i];
      if (sorted) continue;
      const order = Array.from({ length: t.n }, (_, i) => i).sort((a, b) => t.time[a] - t.time[b]);
      for (const key of ['time', 'x', 'y']) t[key] = Float64Array.from(order, (i) => t[key][i]);
    }
    if (reader.rest() !== 0) throw new Error('the track stream has ' + reader.rest() + ' bytes left over');
    return out;
  }

  // The team holds its last commands during these ticks (a replan is being computed).
  const maxTick = Math.ceil(endTime / dt) + 2;
  const holding = new Uint8Array(maxTick + 1);
  for (const [a, b] of D.latency_ticks) for (let k = a; k <= Math.min(b, maxTick); ++k) holding[k] = 1;

  // Index of the last sample of vehicle v at or before time t (-1 before its first).
  function sampleIndex(v, t) {
    const tr = tracks[v];
    const tt = t + 1e-9 * dt;
    let lo = 0, hi = tr.n - 1;
    if (hi < 0 || tr.time[0] > tt) return -1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (tr.time[mid] <= tt) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  // Samples i and i + 1 are one control period apart or less (no gap between runs).
  const adjacent = (tr, i) => i + 1 < tr.n && tr.time[i + 1] - tr.time[i] <= dt * (1 + 1e-6);
  const tickOf = (time) => Math.min(maxTick, Math.floor(time / dt + 1e-6));

  // Position and heading of vehicle v at time t, interpolated between its samples.
  function vehicleAt(v, t) {
    const tr = tracks[v];
    const i = sampleIndex(v, t);
    if (i < 0) {
      const s = V[v].start;
      return { x: s[0], y: s[1], h: 0, i: -1, speed: 0, done: false };
    }
    const contiguous = adjacent(tr, i);
    let x = tr.x[i], y = tr.y[i];
    let j = contiguous ? i + 1 : Math.max(0, i - 1);
    while (!contiguous && j > 0 && tr.time[j] === tr.time[i]) --j;  // an arrival at a tick's start repeats its time
    const dx = contiguous ? tr.x[i + 1] - x : x - tr.x[j];
    const dy = contiguous ? tr.y[i + 1] - y : y - tr.y[j];
    const span = contiguous ? tr.time[i + 1] - tr.time[i] : tr.time[i] - tr.time[j];
    if (contiguous && span > 0) {
      const f = Math.min(1, Math.max(0, (t - tr.time[i]) / span));
      x += f * dx;
      y += f * dy;
    }
    const arrived = V[v].arrival_time !== null && t >= V[v].arrival_time;
    return { x, y, h: Math.atan2(dy, dx), i, speed: span > 0 ? Math.hypot(dx, dy) / span : 0, done: i === tr.n - 1 && arrived };
  }

  // Plans: which plan is in force for each vehicle at time t (plans are in applied order).
  const plansByVehicle = [];
  for (let v = 0; v < nV; ++v) plansByVehicle.push([]);
  D.plans.forEach((p, pi) => {
    for (const pv of p.vehicles) {
      const [n, coded] = pv.points;
      const pts = new Float64Array(2 * n);
      const reader = runReader(base64Bytes(coded));
      reader.run(n, (k, X, Y) => { pts[2 * k] = ox + X * q; pts[2 * k + 1] = oy + Y * q; });
      const cum = new Float64Array(pts.length / 2);
      for (let k = 1; k < cum.length; ++k)
        cum[k] = cum[k - 1] + Math.hypot(pts[2 * k] - pts[2 * k - 2], pts[2 * k + 1] - pts[2 * k - 1]);
      plansByVehicle[pv.vehicle].push({ plan: pi, applied: p.applied_time, t0: pv.t0, speed: pv.speed, pts, cum });
    }
  });
  function planIndexAt(v, t) {
    const ps = plansByVehicle[v];
    let k = -1;
    for (let i = 0; i < ps.length; ++i) if (ps[i].applied <= t + 1e-9) k = i;
    return k;
  }
  function teamPlanAt(t) {
    let k = 0;
    D.plans.forEach((p, i) => { if (p.applied_time <= t + 1e-9) k = i; });
    return k;
  }
  // Where the plan in force says the vehicle should be: its desired position.
  function desiredAt(pl, t) {
    const s = Math.max(0, (t - pl.t0) * pl.speed);
    const c = pl.cum, n = c.length;
    if (n === 1 || s >= c[n - 1]) return [pl.pts[2 * n - 2], pl.pts[2 * n - 1]];
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (c[m] <= s) lo = m; else hi = m; }
    const f = (s - c[lo]) / Math.max(1e-300, c[hi] - c[lo]);
    return [pl.pts[2 * lo] + f * (pl.pts[2 * hi] - pl.pts[2 * lo]), pl.pts[2 * lo + 1] + f * (pl.pts[2 * hi + 1] - pl.pts[2 * lo + 1])];
  }

  const popups = [];
  for (let j = 0; j < nT; ++j) if (T.popup[j]) popups.push(j);
  function popupShown(j, t) { return T.detected[j] !== null && T.detected[j] <= t + 1e-9; }
  function popupsShownAt(t) { return popups.filter((j) => popupShown(j, t)); }

  // ---------------------------------------------------------------- view
  const layers = ['base', 'plans', 'tracks', 'top'].map((n) => $('layer-' + n));
  const ctx = layers.map((c) => c.getContext('2d'));
  const [cBase, cPlans, cTracks, cTop] = ctx;
  const mapBox = $('map');
  const margin = { left: 62, right: 16, top: 16, bottom: 44 };
  const view = { scale: 1, x0: 0, y0: 0, w: 0, h: 0, dpr: 1 };  // x0, y0: world at the plot's lower left
  const field = D.field;

  function fit() {
    const pw = Math.max(10, view.w - margin.left - margin.right), ph = Math.max(10, view.h - margin.top - margin.bottom);
    const fw = field[2] - field[0], fh = field[3] - field[1];
    view.scale = Math.min(pw / fw, ph / fh);
    view.x0 = field[0] - (pw / view.scale - fw) / 2;
    view.y0 = field[1] - (ph / view.scale - fh) / 2;
  }
  const px = (x) => margin.left + (x - view.x0) * view.scale;
  const py = (y) => view.h - margin.bottom - (y - view.y0) * view.scale;

  function resize() {
    view.dpr = window.devicePixelRatio || 1;
    view.w = mapBox.clientWidth;
    view.h = mapBox.clientHeight;
    for (const c of layers) {
      c.width = Math.round(view.w * view.dpr);
      c.height = Math.round(view.h * view.dpr);
      c.style.width = view.w + 'px';
      c.style.height = view.h + 'px';
    }
    for (const g of ctx) g.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
  }

  // A 1-2-5 step near `raw`.
  function niceStep(raw) {
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    const m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }
  function formatMetres(v, step) {
    const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    return v.toFixed(Math.min(digits, 6));
  }
  function lengthLabel(m) {
    if (m >= 1000) return (m / 1000).toPrecision(3).replace(/\.?0+$/, '') + ' km';
    if (m >= 1) return m.toPrecision(3).replace(/\.?0+$/, '') + ' m';
    if (m >= 0.01) return (m * 100).toPrecision(3).replace(/\.?0+$/, '') + ' cm';
    return (m * 1000).toPrecision(3).replace(/\.?0+$/, '') + ' mm';
  }
  function circle(g, x, y, r) { g.beginPath(); g.arc(px(x), py(y), Math.max(r * view.scale, 0.5), 0, 2 * Math.PI); }
  const show = (id) => $(id).checked;

  function drawBase() {
    const g = cBase;
    g.clearRect(0, 0, view.w, view.h);
    g.fillStyle = '#ffffff';
    g.fillRect(0, 0, view.w, view.h);
    const plotW = view.w - margin.left - margin.right, plotH = view.h - margin.top - margin.bottom;
    g.save();
    g.beginPath();
    g.rect(margin.left, margin.top, plotW, plotH);
    g.clip();
    g.fillStyle = '#fafafa';
    g.fillRect(px(field[0]), py(field[3]), (field[2] - field[0]) * view.scale, (field[3] - field[1]) * view.scale);
    g.strokeStyle = '#bbb';
    g.lineWidth = 1;
    g.strokeRect(px(field[0]), py(field[3]), (field[2] - field[0]) * view.scale, (field[3] - field[1]) * view.scale);
    // Known threats: lethal radius shaded, centre dotted.
    const labels = show('show-labels') && nT <= 80;
    g.fillStyle = tint(P.known_threat, 0.2);
    g.strokeStyle = tint(P.known_threat, 0.7);
    for (let j = 0; j < nT; ++j) {
      if (T.popup[j]) continue;
      circle(g, T.x[j], T.y[j], T.lethal_radius[j]);
      g.fill();
      g.stroke();
    }
    g.fillStyle = P.known_threat;
    for (let j = 0; j < nT; ++j) {
      if (T.popup[j]) continue;
      g.fillRect(px(T.x[j]) - 1, py(T.y[j]) - 1, 2, 2);
      if (labels) g.fillText(T.id[j], px(T.x[j]) + 4, py(T.y[j]) - 4);
    }
    // Starts (squares) and targets (stars) with the capture radius, as in every cti figure.
    V.forEach((v) => {
      g.fillStyle = v.color;
      g.strokeStyle = '#222';
      g.lineWidth = 1;
      g.fillRect(px(v.start[0]) - 4.5, py(v.start[1]) - 4.5, 9, 9);
      g.strokeRect(px(v.start[0]) - 4.5, py(v.start[1]) - 4.5, 9, 9);
      g.strokeStyle = v.color;
      g.setLineDash([3, 3]);
      circle(g, v.target[0], v.target[1], v.capture_radius);
      g.stroke();
      g.setLineDash([]);
      starPath(g, px(v.target[0]), py(v.target[1]), 7);
      g.fill();
      g.strokeStyle = '#222';
      g.lineWidth = 0.8;
      g.stroke();
    });
    g.restore();

    // Axes in metres.
    g.strokeStyle = '#444';
    g.fillStyle = '#333';
    g.lineWidth = 1;
    g.font = '11px system-ui, sans-serif';
    g.strokeRect(margin.left + 0.5, margin.top + 0.5, plotW, plotH);
    const step = niceStep(90 / view.scale);
    const xa = view.x0, xb = view.x0 + plotW / view.scale, ya = view.y0, yb = view.y0 + plotH / view.scale;
    g.textAlign = 'center';
    g.textBaseline = 'top';
    for (let x = Math.ceil(xa / step) * step; x <= xb; x += step) {
      const X = Math.round(px(x)) + 0.5;
      g.beginPath(); g.moveTo(X, view.h - margin.bottom); g.lineTo(X, view.h - margin.bottom + 5); g.stroke();
      g.fillText(formatMetres(x, step), X, view.h - margin.bottom + 7);
    }
    g.fillText('x (m)', margin.left + plotW / 2, view.h - 16);
    g.textAlign = 'right';
    g.textBaseline = 'middle';
    for (let y = Math.ceil(ya / step) * step; y <= yb; y += step) {
      const Y = Math.round(py(y)) + 0.5;
      g.beginPath(); g.moveTo(margin.left, Y); g.lineTo(margin.left - 5, Y); g.stroke();
      g.fillText(formatMetres(y, step), margin.left - 7, Y);
    }
    g.save();
    g.translate(14, margin.top + plotH / 2);
    g.rotate(-Math.PI / 2);
    g.textAlign = 'center';
    g.fillText('y (m)', 0, 0);
    g.restore();
    // Scale bar, lower right inside the plot.
    const bar = niceStep(plotW / 5 / view.scale);
    const bx1 = margin.left + plotW - 14, bx0 = bx1 - bar * view.scale, by = view.h - margin.bottom - 14;
    g.fillStyle = 'rgba(255,255,255,0.8)';
    g.fillRect(bx0 - 6, by - 18, bx1 - bx0 + 12, 26);
    g.strokeStyle = '#222';
    g.lineWidth = 2;
    g.beginPath(); g.moveTo(bx0, by - 4); g.lineTo(bx0, by); g.lineTo(bx1, by); g.lineTo(bx1, by - 4); g.stroke();
    g.lineWidth = 1;
    g.fillStyle = '#222';
    g.textAlign = 'center';
    g.textBaseline = 'bottom';
    g.fillText(lengthLabel(bar), (bx0 + bx1) / 2, by - 5);
  }

  function strokePolyline(g, pts) {
    g.beginPath();
    g.moveTo(px(pts[0]), py(pts[1]));
    let lx = px(pts[0]), ly = py(pts[1]);
    for (let k = 2; k < pts.length; k += 2) {
      const X = px(pts[k]), Y = py(pts[k + 1]);
      if (Math.abs(X - lx) + Math.abs(Y - ly) >= 0.7 || k + 2 >= pts.length) { g.lineTo(X, Y); lx = X; ly = Y; }
    }
    g.stroke();
  }

  // The plans layer depends on the plan in force per vehicle and on the pop-ups detected.
  let plansKey = '';
  function drawPlans(t) {
    const inForce = [];
    for (let v = 0; v < nV; ++v) inForce.push(planIndexAt(v, t));
    const shown = popupsShownAt(t);
    const key = inForce.join(',') + '|' + shown.length + '|' + show('show-plan') + show('show-old-plans') + show('show-hidden') + show('show-labels');
    if (key === plansKey) return;
    plansKey = key;
    const g = cPlans;
    g.clearRect(0, 0, view.w, view.h);
    g.save();
    g.beginPath();
    g.rect(margin.left, margin.top, view.w - margin.left - margin.right, view.h - margin.top - margin.bottom);
    g.clip();
    g.lineWidth = 1;
    for (let v = 0; v < nV; ++v) {
      const ps = plansByVehicle[v];
      g.strokeStyle = V[v].color;
      if (show('show-old-plans')) {
        g.globalAlpha = 0.4;
        g.setLineDash([4, 3]);
        for (let i = 0; i < inForce[v]; ++i) strokePolyline(g, ps[i].pts);
      }
      g.setLineDash([]);
      g.globalAlpha = 0.9;
      if (show('show-plan') && inForce[v] >= 0) strokePolyline(g, ps[inForce[v]].pts);
    }
    g.globalAlpha = 1;
    // Pop-ups: detected ones in the pop-up colour with their id, undetected ones (on request) dashed.
    for (const j of popups) {
      const on = popupShown(j, t);
      if (!on && !show('show-hidden')) continue;
      circle(g, T.x[j], T.y[j], T.lethal_radius[j]);
      if (on) {
        g.fillStyle = tint(P.popup, 0.3);
        g.fill();
        g.strokeStyle = P.popup_edge;
        g.lineWidth = 1.5;
        g.stroke();
        g.fillStyle = P.popup_edge;
        g.fillRect(px(T.x[j]) - 2, py(T.y[j]) - 2, 4, 4);
        if (show('show-labels')) { g.font = 'bold 11px system-ui, sans-serif'; g.fillText(T.id[j], px(T.x[j]) + 5, py(T.y[j]) - 5); }
      } else {
        g.strokeStyle = tint(P.popup, 0.6);
        g.lineWidth = 1;
        g.setLineDash([2, 3]);
        g.stroke();
        g.setLineDash([]);
      }
    }
    g.restore();
  }

  // Flown tracks. What is drawn of a track is decimated to the zoom: a sample is kept when it
  // lies 0.8 px or more (in x plus y) from the last kept one, starts a run, changes the team's
  // hold state, or ends the track. The kept samples depend on the scale only, so they are
  // computed once per vehicle and zoom, and panning and seeking only stroke them: an hour at
  // 10 Hz costs what its pixels cost.
  const kept = { scale: -1, idx: new Array(nV).fill(null), gap: new Array(nV).fill(null) };
  function keptSamples(v) {
    if (kept.scale !== view.scale) {
      kept.scale = view.scale;
      kept.idx.fill(null);
      kept.gap.fill(null);
    }
    if (kept.idx[v]) return kept.idx[v];
    const tr = tracks[v], tol = 0.8 / view.scale;
    const idx = [], gap = [];
    let lx = 0, ly = 0, lh = -1;
    for (let k = 0; k < tr.n; ++k) {
      const h = holding[tickOf(tr.time[k])];
      const starts = k === 0 || !adjacent(tr, k - 1);
      if (starts || h !== lh || k === tr.n - 1 || Math.abs(tr.x[k] - lx) + Math.abs(tr.y[k] - ly) >= tol) {
        idx.push(k);
        gap.push(starts ? 1 : 0);
        lx = tr.x[k]; ly = tr.y[k]; lh = h;
      }
    }
    kept.idx[v] = Int32Array.from(idx);
    kept.gap[v] = Uint8Array.from(gap);
    return kept.idx[v];
  }
  // The tracks are drawn incrementally up to time t: from each vehicle's last drawn kept
  // sample on. A step back in time or a new view redraws them from the start.
  const drawn = { upTo: new Int32Array(nV).fill(-1), lx: new Float64Array(nV), ly: new Float64Array(nV), t: -1 };
  function resetTracks() {
    drawn.upTo.fill(-1);
    drawn.t = -1;
    cTracks.clearRect(0, 0, view.w, view.h);
  }
  function drawTracks(t) {
    if (t < drawn.t) resetTracks();
    drawn.t = t;
    if (!show('show-tracks')) return;
    const g = cTracks;
    g.save();
    g.beginPath();
    g.rect(margin.left, margin.top, view.w - margin.left - margin.right, view.h - margin.top - margin.bottom);
    g.clip();
    g.lineCap = 'round';
    g.lineJoin = 'round';
    for (let v = 0; v < nV; ++v) {
      const tr = tracks[v];
      const last = sampleIndex(v, t);
      if (last < 0) continue;
      const idx = keptSamples(v), gap = kept.gap[v];
      // The kept samples at or before `last`: idx[0 .. upto].
      let lo = 0, hi = idx.length - 1;
      while (lo < hi) { const m = (lo + hi + 1) >> 1; if (idx[m] <= last) lo = m; else hi = m - 1; }
      const upto = lo;
      let i = drawn.upTo[v];
      if (upto <= i) continue;
      if (i < 0) {
        i = 0;
        drawn.lx[v] = px(tr.x[idx[0]]);
        drawn.ly[v] = py(tr.y[idx[0]]);
      }
      // Two paths per vehicle: stretches under control, and those flown blind (hollow). Each
      // is a polyline that lifts the pen only where the other takes over or a run starts.
      const flown = new Path2D(), blind = new Path2D();
      let lx = drawn.lx[v], ly = drawn.ly[v], pen = null;
      for (let m = i + 1; m <= upto; ++m) {
        const k = idx[m];
        const X = px(tr.x[k]), Y = py(tr.y[k]);
        if (gap[m]) {
          pen = null;
        } else {
          const p = holding[tickOf(tr.time[k])] ? blind : flown;
          if (p !== pen) { p.moveTo(lx, ly); pen = p; }
          p.lineTo(X, Y);
        }
        lx = X; ly = Y;
      }
      drawn.upTo[v] = upto;
      drawn.lx[v] = lx; drawn.ly[v] = ly;
      g.strokeStyle = V[v].color;
      g.lineWidth = 2.5;
      g.stroke(flown);
      g.lineWidth = 4;
      g.stroke(blind);
      g.strokeStyle = '#ffffff';
      g.lineWidth = 2;
      g.stroke(blind);
    }
    g.restore();
  }

  // Vehicles, sensor ranges, plan positions and the detection highlight: every frame.
  const highlightFor = 4.0 * Math.max(1, endTime / 120);  // s of mission time a detection stays marked
  function drawTop(t) {
    const g = cTop;
    g.clearRect(0, 0, view.w, view.h);
    g.save();
    g.beginPath();
    g.rect(margin.left, margin.top, view.w - margin.left - margin.right, view.h - margin.top - margin.bottom);
    g.clip();
    const states = [];
    for (let v = 0; v < nV; ++v) states.push(vehicleAt(v, t));
    // Detections in the last few seconds: the detecting vehicle ringed, a line to the pop-up.
    for (const j of popups) {
      const td = T.detected[j];
      if (td === null || td > t + 1e-9 || t - td > highlightFor) continue;
      const by = T.detected_by[j];
      const a = 1 - (t - td) / highlightFor;
      g.strokeStyle = tint(P.popup_edge, a.toFixed(3));
      g.lineWidth = 2;
      const rr = T.lethal_radius[j] * view.scale + 6 + 10 * (1 - a);
      g.beginPath(); g.arc(px(T.x[j]), py(T.y[j]), rr, 0, 2 * Math.PI); g.stroke();
      if (by !== null && by >= 0) {
        const s = states[by];
        g.setLineDash([5, 4]);
        g.beginPath(); g.moveTo(px(s.x), py(s.y)); g.lineTo(px(T.x[j]), py(T.y[j])); g.stroke();
        g.setLineDash([]);
        g.lineWidth = 3;
        g.beginPath(); g.arc(px(s.x), py(s.y), 13, 0, 2 * Math.PI); g.stroke();
      }
    }
    for (let v = 0; v < nV; ++v) {
      const s = states[v];
      const X = px(s.x), Y = py(s.y);
      const col = V[v].color;
      // The last stretch of track, from the last drawn sample to the vehicle.
      if (show('show-tracks') && drawn.upTo[v] >= 0) {
        g.strokeStyle = col;
        g.lineWidth = 2.5;
        g.beginPath(); g.moveTo(drawn.lx[v], drawn.ly[v]); g.lineTo(X, Y); g.stroke();
      }
      if (show('show-sensors') && V[v].sensor_range > 0 && !s.done) {
        g.strokeStyle = col;
        g.globalAlpha = 0.35;
        g.lineWidth = 1;
        circle(g, s.x, s.y, V[v].sensor_range);
        g.stroke();
        g.globalAlpha = 1;
      }
      const pi = planIndexAt(v, t);
      if (show('show-desired') && pi >= 0 && !s.done) {
        const d = desiredAt(plansByVehicle[v][pi], t);
        g.strokeStyle = col;
        g.lineWidth = 1.5;
        g.beginPath(); g.arc(px(d[0]), py(d[1]), 4, 0, 2 * Math.PI); g.stroke();
      }
    }
    // Hits so far: a cross where the vehicle entered the lethal radius.
    for (const [v, time, x, y] of hits) {
      if (time > t + 1e-9) continue;
      const X = px(x), Y = py(y);
      g.lineWidth = 4;
      g.strokeStyle = '#ffffff';
      g.beginPath(); g.moveTo(X - 6, Y - 6); g.lineTo(X + 6, Y + 6); g.moveTo(X - 6, Y + 6); g.lineTo(X + 6, Y - 6); g.stroke();
      g.lineWidth = 2;
      g.strokeStyle = P.hit;
      g.stroke();
    }
    // Markers last, on top of everything: a triangle pointing along the heading.
    g.font = '11px system-ui, sans-serif';
    g.textBaseline = 'bottom';
    g.textAlign = 'left';
    for (let v = 0; v < nV; ++v) {
      const s = states[v];
      const X = px(s.x), Y = py(s.y);
      g.save();
      g.translate(X, Y);
      g.rotate(-s.h);
      g.beginPath();
      g.moveTo(9, 0); g.lineTo(-6, 5.5); g.lineTo(-3, 0); g.lineTo(-6, -5.5); g.closePath();
      g.fillStyle = V[v].color;
      g.fill();
      g.strokeStyle = '#111';
      g.lineWidth = 1;
      g.stroke();
      g.beginPath(); g.arc(0, 0, 2.5, 0, 2 * Math.PI); g.fill();  // the exact position, unstroked
      g.restore();
      if (s.done) { g.strokeStyle = '#111'; g.lineWidth = 1.5; g.beginPath(); g.arc(X, Y, 8, 0, 2 * Math.PI); g.stroke(); }
      if (show('show-labels') && nV <= 30) { g.fillStyle = '#111'; g.fillText(V[v].id, X + 8, Y - 6); }
    }
    g.restore();
    return states;
  }

  // ---------------------------------------------------------------- range chart
  const rangeC = $('range'), rangeCur = $('range-cursor');
  const chart = { w: 0, h: 0, l: 46, r: 8, t: 8, b: 24, rmax: 1 };
  const chartX = (t) => chart.l + (t / Math.max(endTime, 1e-9)) * (chart.w - chart.l - chart.r);
  const chartY = (r) => chart.h - chart.b - (r / chart.rmax) * (chart.h - chart.t - chart.b);
  function drawRangeChart() {
    const box = $('range-box');
    const dpr = window.devicePixelRatio || 1;
    chart.w = box.clientWidth;
    chart.h = box.clientHeight;
    for (const c of [rangeC, rangeCur]) {
      c.width = Math.round(chart.w * dpr); c.height = Math.round(chart.h * dpr);
      c.style.width = chart.w + 'px'; c.style.height = chart.h + 'px';
      c.getContext('2d').setTransform(dpr, 0, 0, dpr, 0, 0);
    }
    const g = rangeC.getContext('2d');
    let rmax = 0;
    const ranges = tracks.map((tr, v) => {
      const r = new Float64Array(tr.n);
      for (let k = 0; k < tr.n; ++k) { r[k] = Math.hypot(tr.x[k] - V[v].target[0], tr.y[k] - V[v].target[1]); rmax = Math.max(rmax, r[k]); }
      return r;
    });
    chart.rmax = rmax > 0 ? rmax * 1.05 : 1;
    g.clearRect(0, 0, chart.w, chart.h);
    g.strokeStyle = '#888';
    g.lineWidth = 1;
    g.strokeRect(chart.l + 0.5, chart.t + 0.5, chart.w - chart.l - chart.r, chart.h - chart.t - chart.b);
    g.fillStyle = '#444';
    g.font = '10px system-ui, sans-serif';
    g.textAlign = 'center';
    g.textBaseline = 'top';
    const ts = niceStep(endTime / 5 || 1);
    for (let t = 0; t <= endTime + 1e-9; t += ts) g.fillText(formatMetres(t, ts), chartX(t), chart.h - chart.b + 3);
    g.fillText('t (s)', chart.w - 16, chart.h - 11);
    g.textAlign = 'right';
    g.textBaseline = 'middle';
    const rs = niceStep(chart.rmax / 4);
    for (let r = 0; r <= chart.rmax; r += rs) g.fillText(formatMetres(r, rs), chart.l - 4, chartY(r));
    g.save();
    g.translate(10, chart.t + (chart.h - chart.t - chart.b) / 2);
    g.rotate(-Math.PI / 2);
    g.textAlign = 'center';
    g.fillText('range (m)', 0, 0);
    g.restore();
    // Planned TOT (the last plan's), dashed.
    g.setLineDash([4, 3]);
    g.strokeStyle = P.reference;
    const tot = D.final_planned_tot;
    g.beginPath(); g.moveTo(chartX(tot), chart.t); g.lineTo(chartX(tot), chart.h - chart.b); g.stroke();
    g.setLineDash([]);
    // Each vehicle's range, one point per pixel column at most.
    ranges.forEach((r, v) => {
      const tr = tracks[v];
      g.strokeStyle = V[v].color;
      g.lineWidth = 1.2;
      g.beginPath();
      let lastX = -1;
      for (let k = 0; k < tr.n; ++k) {
        const X = chartX(tr.time[k]);
        if (k > 0 && X - lastX < 0.5 && k !== tr.n - 1) continue;
        if (k === 0) g.moveTo(X, chartY(r[k])); else g.lineTo(X, chartY(r[k]));
        lastX = X;
      }
      g.stroke();
    });
  }
  function drawRangeCursor(t) {
    const g = rangeCur.getContext('2d');
    g.clearRect(0, 0, chart.w, chart.h);
    g.strokeStyle = '#222';
    g.lineWidth = 1;
    const X = Math.round(chartX(t)) + 0.5;
    g.beginPath(); g.moveTo(X, chart.t); g.lineTo(X, chart.h - chart.b); g.stroke();
  }

  // ---------------------------------------------------------------- panel
  // The mission's events with each entry into a lethal radius among them.
  const hits = D.hits_at || [];
  const events = D.events.concat(hits.map(([v, time, , , j]) => ({
    time, type: 'hit', vehicle: V[v].id, threats: T.id[j], planner_ms: null, latency_s: null,
    detail: 'entered the lethal radius', summary: V[v].id + ' enters the lethal radius of ' + T.id[j] + '.' })));
  events.sort((a, b) => a.time - b.time);  // stable: a hit after the events of its instant
  const eventList = $('events');
  // Each event as a sentence; what the planner reported (status, timings, its message) is
  // the row's tooltip, for whoever wants it.
  const eventRows = events.map((e) => {
    const li = document.createElement('li');
    li.innerHTML = '<span class="t"></span><span class="d"></span>';
    if (e.type === 'hit') li.classList.add('hit');
    if (e.type === 'plan_kept' || (e.type === 'replan' && /^status (?!ok)/.test(e.detail))) li.classList.add('failed');
    li.children[0].textContent = e.time.toFixed(2) + ' s';
    li.children[1].textContent = e.summary || e.detail;
    const report = [e.type];
    if (e.planner_ms !== null) report.push('planner ' + e.planner_ms.toFixed(1) + ' ms');
    if (e.latency_s !== null) report.push('latency ' + e.latency_s.toFixed(2) + ' s');
    if (e.detail) report.push(e.detail);
    li.title = report.join('; ');
    li.addEventListener('click', () => { pause(); seek(e.time); });
    eventList.appendChild(li);
    return li;
  });
  let currentEvent = -1;
  eventRows.forEach((li) => li.classList.add('future'));
  function updateEvents(t) {
    let lo = 0, hi = events.length;  // k: the last event at or before t
    while (lo < hi) { const m = (lo + hi) >> 1; if (events[m].time <= t + 1e-9) lo = m + 1; else hi = m; }
    const k = lo - 1;
    if (k === currentEvent) return;
    // Only the rows between the old and the new current event change.
    for (let i = Math.max(0, Math.min(k, currentEvent)); i <= Math.max(k, currentEvent); ++i) {
      eventRows[i].classList.toggle('current', i === k);
      eventRows[i].classList.toggle('future', i > k);
    }
    currentEvent = k;
    if (k >= 0) {
      const li = eventRows[k];
      const top = li.offsetTop - eventList.offsetTop;
      if (top < eventList.scrollTop || top > eventList.scrollTop + eventList.clientHeight - li.clientHeight)
        eventList.scrollTop = Math.max(0, top - eventList.clientHeight / 2);
    }
  }

  const tbody = $('vehicles').tBodies[0];
  const rows = V.map((v) => {
    const tr = document.createElement('tr');
    tr.innerHTML = '<td><span class="sw"></span></td><td></td><td></td><td></td><td></td><td></td>';
    tr.children[0].firstChild.style.background = v.color;
    tr.children[0].appendChild(document.createTextNode(v.id));
    tr.dataset.vehicle = v.id;
    tbody.appendChild(tr);
    return tr;
  });
  function updateTable(t, states) {
    const step = niceStep((field[2] - field[0]) / 1e4);
    states.forEach((s, v) => {
      const c = rows[v].children;
      c[1].textContent = formatMetres(s.x, step);
      c[2].textContent = formatMetres(s.y, step);
      c[3].textContent = s.i < 0 ? '-' : s.speed.toPrecision(3);
      c[4].textContent = formatMetres(Math.hypot(s.x - V[v].target[0], s.y - V[v].target[1]), step);
      const at = V[v].arrival_time;
      c[5].textContent = at !== null && t >= at ? 'arrived ' + at.toFixed(2) + ' s' : 'flying';
      rows[v].dataset.x = s.x;
      rows[v].dataset.y = s.y;
    });
  }

  function updateStatus(t) {
    $('time').textContent = 't = ' + t.toFixed(2) + ' s';
    $('popups-shown').textContent = String(popupsShownAt(t).length);
    const k = teamPlanAt(t);
    $('plan-in-force').textContent = k === 0 ? 'initial (TOT ' + D.plans[0].tot.toFixed(2) + ' s)'
      : 'replan ' + k + ' of ' + (D.plans.length - 1) + ', applied at ' + D.plans[k].applied_time.toFixed(2) + ' s (TOT ' + D.plans[k].tot.toFixed(2) + ' s)';
    let arrived = 0;
    for (const v of V) if (v.arrival_time !== null && v.arrival_time <= t) ++arrived;
    $('arrived').textContent = arrived + ' of ' + nV;
    const tick = Math.floor(t / dt + 1e-9);
    $('hold').textContent = tick <= maxTick && holding[tick] ? 'holding last commands (replanning)' : '';
  }

  // ---------------------------------------------------------------- time and playback
  const slider = $('slider');
  slider.max = String(endTime);
  slider.step = String(dt);
  $('end').textContent = '/ ' + endTime.toFixed(2) + ' s';
  $('popups-total').textContent = String(popups.length);
  const speeds = [0.1, 0.25, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000];
  const speedSel = $('speed');
  for (const s of speeds) { const o = document.createElement('option'); o.value = String(s); o.textContent = s + '\u00d7'; speedSel.appendChild(o); }
  speedSel.value = String(speeds.find((s) => endTime / s <= 40) || speeds[speeds.length - 1]);

  let now = 0, playing = false, lastFrame = 0, lastPanel = 0;
  const stats = { frames: 0, drawMs: [], frameAt: [] };
  function render(t, full) {
    const t0 = performance.now();
    drawPlans(t);
    drawTracks(t);
    const states = drawTop(t);
    drawRangeCursor(t);
    if (full || t0 - lastPanel > 200) {  // the DOM panel at 5 Hz while playing
      updateEvents(t);  // first: its scroll position reads the layout, which the table's writes dirty
      updateTable(t, states);
      updateStatus(t);
      lastPanel = t0;
    }
    slider.value = String(t);
    stats.frames++;
    if (stats.drawMs.length < 100000) stats.drawMs.push(performance.now() - t0);
  }
  function seek(t) {
    now = Math.min(endTime, Math.max(0, t));
    render(now, true);
  }
  // Each play() starts its own chain of animation frames; a pause and a play within one frame
  // leave the old chain's callback pending, so a chain runs only while it is the current one.
  let chain = 0;
  function frame(id, ts) {
    if (!playing || id !== chain) return;
    const wall = lastFrame ? (ts - lastFrame) / 1000 : 0;
    lastFrame = ts;
    if (stats.frameAt.length < 100000) stats.frameAt.push(ts);
    now = Math.min(endTime, now + wall * Number(speedSel.value));
    render(now, now >= endTime);
    if (now >= endTime) { pause(); return; }
    requestAnimationFrame((t) => frame(id, t));
  }
  function play() {
    if (playing) return;
    if (now >= endTime) seek(0);
    playing = true;
    lastFrame = 0;
    $('play').innerHTML = '&#10074;&#10074; pause';
    const id = ++chain;
    requestAnimationFrame((t) => frame(id, t));
  }
  function pause() {
    playing = false;
    $('play').innerHTML = '&#9654; play';
    render(now, true);
  }
  $('play').addEventListener('click', () => (playing ? pause() : play()));
  slider.addEventListener('input', () => seek(Number(slider.value)));
  document.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLInputElement && e.target.type !== 'range' && e.target.type !== 'checkbox') return;
    const step = (e.shiftKey ? 100 : 10) * dt;
    if (e.key === ' ') { e.preventDefault(); playing ? pause() : play(); }
    else if (e.key === 'ArrowRight') { e.preventDefault(); seek(now + step); }
    else if (e.key === 'ArrowLeft') { e.preventDefault(); seek(now - step); }
    else if (e.key === 'Home') seek(0);
    else if (e.key === 'End') seek(endTime);
  });
  for (const id of ['show-tracks', 'show-plan', 'show-old-plans', 'show-desired', 'show-sensors', 'show-hidden', 'show-labels'])
    $(id).addEventListener('change', () => { redrawAll(); });

  function redrawAll() {
    drawBase();
    plansKey = '';
    resetTracks();
    render(now, true);
  }
  // Zoom and pan events come faster than a large mission redraws: at most one redraw a frame.
  let redrawPending = false;
  function requestRedraw() {
    if (redrawPending) return;
    redrawPending = true;
    requestAnimationFrame(() => { redrawPending = false; redrawAll(); });
  }

  // Zoom about the cursor, pan by dragging, fit on double-click.
  mapBox.addEventListener('wheel', (e) => {
    e.preventDefault();
    const r = mapBox.getBoundingClientRect();
    const mx = e.clientX - r.left, my = e.clientY - r.top;
    const wx = view.x0 + (mx - margin.left) / view.scale, wy = view.y0 + (view.h - margin.bottom - my) / view.scale;
    view.scale *= Math.exp(-e.deltaY * 0.0015);
    view.x0 = wx - (mx - margin.left) / view.scale;
    view.y0 = wy - (view.h - margin.bottom - my) / view.scale;
    requestRedraw();
  }, { passive: false });
  let drag = null;
  mapBox.addEventListener('mousedown', (e) => { drag = { x: e.clientX, y: e.clientY, x0: view.x0, y0: view.y0 }; mapBox.classList.add('dragging'); });
  window.addEventListener('mousemove', (e) => {
    if (!drag) return;
    view.x0 = drag.x0 - (e.clientX - drag.x) / view.scale;
    view.y0 = drag.y0 + (e.clientY - drag.y) / view.scale;
    requestRedraw();
  });
  window.addEventListener('mouseup', () => { drag = null; mapBox.classList.remove('dragging'); });
  mapBox.addEventListener('dblclick', () => { fit(); redrawAll(); });
  $('fit').addEventListener('click', () => { fit(); redrawAll(); });
  window.addEventListener('resize', () => { resize(); fit(); drawRangeChart(); redrawAll(); });

  // The map's legend: each mark drawn as the map draws it, in the first vehicle's colour.
  function legend() {
    const col = nV > 0 ? V[0].color : '#777777';
    const items = [
      ['start', (g) => { g.fillStyle = col; g.strokeStyle = '#222'; g.fillRect(7, 5, 9, 9); g.strokeRect(7, 5, 9, 9); }],
      ['target, capture radius', (g) => {
        g.strokeStyle = col; g.setLineDash([3, 3]); g.beginPath(); g.arc(11.5, 9.5, 8, 0, 2 * Math.PI); g.stroke();
        g.setLineDash([]); g.fillStyle = col; starPath(g, 11.5, 9.5, 6); g.fill(); g.strokeStyle = '#222'; g.lineWidth = 0.8; g.stroke(); }],
      ['vehicle (heading)', (g) => {
        g.beginPath(); g.moveTo(20, 9.5); g.lineTo(5, 15); g.lineTo(8, 9.5); g.lineTo(5, 4); g.closePath();
        g.fillStyle = col; g.fill(); g.strokeStyle = '#111'; g.stroke(); }],
      ['known threat (lethal radius)', (g) => {
        g.beginPath(); g.arc(11.5, 9.5, 7, 0, 2 * Math.PI); g.fillStyle = tint(P.known_threat, 0.2); g.fill();
        g.strokeStyle = tint(P.known_threat, 0.7); g.stroke(); g.fillStyle = P.known_threat; g.fillRect(10.5, 8.5, 2, 2); }],
      ['pop-up, once detected', (g) => {
        g.beginPath(); g.arc(11.5, 9.5, 7, 0, 2 * Math.PI); g.fillStyle = tint(P.popup, 0.3); g.fill();
        g.strokeStyle = P.popup_edge; g.lineWidth = 1.5; g.stroke(); }],
      ['plan in force', (g) => { g.strokeStyle = col; g.globalAlpha = 0.9; g.beginPath(); g.moveTo(2, 9.5); g.lineTo(21, 9.5); g.stroke(); }],
      ['superseded plan', (g) => { g.strokeStyle = col; g.globalAlpha = 0.4; g.setLineDash([4, 3]); g.beginPath(); g.moveTo(2, 9.5); g.lineTo(21, 9.5); g.stroke(); }],
      ['flown', (g) => { g.strokeStyle = col; g.lineWidth = 2.5; g.beginPath(); g.moveTo(2, 9.5); g.lineTo(21, 9.5); g.stroke(); }],
      ['flown on old commands while replanning', (g) => {
        g.strokeStyle = col; g.lineWidth = 4.6; g.beginPath(); g.moveTo(2, 9.5); g.lineTo(21, 9.5); g.stroke();
        g.strokeStyle = '#ffffff'; g.lineWidth = 2.6; g.stroke(); }],
      ['where the plan puts it now', (g) => { g.strokeStyle = col; g.lineWidth = 1.5; g.beginPath(); g.arc(11.5, 9.5, 4, 0, 2 * Math.PI); g.stroke(); }],
      ['entry into a lethal radius', (g) => {
        g.beginPath(); g.moveTo(6, 4); g.lineTo(17, 15); g.moveTo(6, 15); g.lineTo(17, 4);
        g.strokeStyle = '#ffffff'; g.lineWidth = 4; g.stroke(); g.strokeStyle = P.hit; g.lineWidth = 2; g.stroke(); }],
    ];
    const list = $('legend');
    for (const [label, draw] of items) {
      const li = document.createElement('li');
      const c = document.createElement('canvas');
      const ratio = window.devicePixelRatio || 1;
      c.width = 23 * ratio; c.height = 19 * ratio;
      c.style.width = '23px'; c.style.height = '19px';
      const g = c.getContext('2d');
      g.scale(ratio, ratio);
      g.lineWidth = 1;
      draw(g);
      li.appendChild(c);
      li.appendChild(document.createTextNode(label));
      list.appendChild(li);
    }
  }

  // ---------------------------------------------------------------- start
  const src = D.source || {};
  $('subtitle').textContent = [D.formulation, 'latency ' + D.latency.model + (D.latency.model === 'fixed' ? ' ' + D.latency.latency_s + ' s' : ''),
    'speed \u00d7' + D.speed_scale, 'seed ' + D.seed, nV + ' vehicles', nT + ' threats (' + popups.length + ' pop-up)',
    src.case_label || src.scenario_file || ''].filter((s) => s).join(' \u00b7 ');
  legend();
  $('mission').textContent = 'Mission: ' + D.termination + ' at ' + endTime.toFixed(2) + ' s, TOT spread '
    + (D.tot_spread_s === null ? '-' : D.tot_spread_s.toFixed(3) + ' s') + ', ' + D.hits + ' hits. cti ' + D.cti_version + '.';

  resize();
  fit();
  drawBase();
  drawRangeChart();
  // #t=SECONDS opens (or, edited, moves) the replay at that time; &play=1 starts it.
  function followHash() {
    const hash = new URLSearchParams(location.hash.replace(/^#/, ''));
    const t = Number(hash.get('t'));
    pause();
    seek(hash.has('t') && Number.isFinite(t) ? t : 0);
    if (hash.get('play') === '1') play();
  }
  followHash();
  window.addEventListener('hashchange', followHash);

  // For scripts and tests: seek, play, read what is drawn, and where a world point is drawn.
  window.ctiReplay = {
    ready: true,
    endTime,
    seek: (t) => { pause(); seek(t); return now; },
    play,
    pause,
    setSpeed: (s) => {
      if (!(s > 0)) throw new Error('speed must be a positive number, got ' + s);
      if (!Array.from(speedSel.options).some((o) => Number(o.value) === s)) {
        const o = document.createElement('option');
        o.value = String(s);
        o.textContent = s + '\u00d7';
        speedSel.appendChild(o);
      }
      speedSel.value = String(s);
      return Number(speedSel.value);
    },
    time: () => now,
    palette: P,
    // Device pixels of the canvases for world point (x, y).
    canvasPixel: (x, y) => [px(x) * view.dpr, py(y) * view.dpr],
    state: () => ({
      time: now,
      events: events.filter((e) => e.time <= now + 1e-9).map((e) => ({ type: e.type, time: e.time, text: e.summary || e.detail })),
      popups_shown: popupsShownAt(now).map((j) => T.id[j]),
      hits: hits.filter((h) => h[1] <= now + 1e-9).map(([v, time, x, y, j]) => ({ vehicle: V[v].id, threat: T.id[j], time, x, y })),
      plan: teamPlanAt(now),
      vehicles: V.map((v, i) => { const s = vehicleAt(i, now); return { id: v.id, x: s.x, y: s.y, color: v.color }; }),
    }),
    // Per rendered frame its drawing time (ms), and per animation frame while playing its time stamp.
    stats: () => ({ frames: stats.frames, drawMs: stats.drawMs.slice(), frameAt: stats.frameAt.slice() }),
    resetStats: () => { stats.frames = 0; stats.drawMs = []; stats.frameAt = []; },
    loadMs: performance.now(),  // from navigation start to the first frame drawn
    samples: () => tracks.reduce((a, tr) => a + tr.n, 0),
  };
})();
