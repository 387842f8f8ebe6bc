// The report's animation and plots, drawn from the JSON in #report-data (see src/report/mod.rs).
// A drawing's g holds point i at g[scalars + d i + c], component c of d (x, z in a planar model;
// x, y, z in a spatial one, which is drawn twice: from the side, x-z, and from the front, y-z).
(function () {
  "use strict";
  var errors = [];
  var status = document.getElementById("status");
  window.addEventListener("error", function (e) {
    errors.push(String(e.message));
    writeStatus();
  });

  var BELT = "#e8700a"; // the belt's colour (tests/report_cli.rs looks for it)
  var OCCUPANT = "#1f4e9c";
  var OTHER = "#888888";
  var SURFACE = "#555555";
  var COLORS = ["#005ab5", "#dc3220", "#008c46", "#787878", "#9b59b6"];
  var SLOW_MOTION = 25; // real time is far too fast to follow
  var VIEW = { w: 520, h: 440 };
  var PLOT = { w: 440, h: 230, left: 58, right: 10, top: 22, bottom: 34 };
  var SVGNS = "http://www.w3.org/2000/svg";

  var data = JSON.parse(document.getElementById("report-data").textContent);
  var views = [];
  data.animations.forEach(function (a) {
    projections(a.layout).forEach(function (p) { views.push(makeView(a, p)); });
  });
  fitViews(views);
  var plots = data.plots.map(makePlot);
  var end = 0;
  views.forEach(function (v) { end = Math.max(end, v.a.t[v.a.t.length - 1] || 0); });
  plots.forEach(function (p) { end = Math.max(end, p.x1); });
  var state = { t: 0, playing: true, last: null };
  var controls = makeControls();
  if (!views.length && !plots.length) controls.box.style.display = "none";

  var hash = /[#&]t=([-0-9.eE]+)/.exec(window.location.hash);
  if (hash) {
    state.playing = false;
    setTime(1e3 * parseFloat(hash[1]));
  } else {
    setTime(0);
    window.requestAnimationFrame(tick);
  }
  controls.play.textContent = state.playing ? "pause" : "play";
  writeStatus();

  function tick(now) {
    if (state.playing) {
      if (state.last !== null) {
        var t = state.t + (now - state.last) / SLOW_MOTION;
        setTime(t > end ? 0 : t);
      }
      state.last = now;
    } else {
      state.last = null;
    }
    window.requestAnimationFrame(tick);
  }

  function makeControls() {
    var box = document.getElementById("controls");
    var play = document.createElement("button");
    var slider = document.createElement("input");
    var label = document.createElement("span");
    slider.type = "range";
    slider.min = 0;
    slider.max = end;
    slider.step = data.frame_step_ms / 5;
    slider.value = 0;
    label.className = "time";
    play.addEventListener("click", function () {
      state.playing = !state.playing;
      play.textContent = state.playing ? "pause" : "play";
    });
    slider.addEventListener("input", function () {
      state.playing = false;
      play.textContent = "play";
      setTime(parseFloat(slider.value));
    });
    box.appendChild(play);
    box.appendChild(slider);
    box.appendChild(label);
    if (data.animations.length) {
      var note = document.createElement("span");
      note.className = "note";
      note.textContent = "slow motion 1:" + SLOW_MOTION + ", frames every " + data.frame_step_ms + " ms";
      box.appendChild(note);
    }
    return { box: box, play: play, slider: slider, label: label };
  }

  function setTime(t) {
    state.t = Math.max(0, Math.min(end, t));
    views.forEach(function (v) { drawView(v, frameAt(v.a.t, state.t)); });
    plots.forEach(function (p) { moveCursor(p, state.t); });
    controls.slider.value = state.t;
    controls.label.textContent = "t = " + state.t.toFixed(1) + " ms";
  }

  // The last frame at or before t (ms).
  function frameAt(times, t) {
    var lo = 0, hi = times.length - 1;
    if (hi < 0) return 0;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (times[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  // ---- the animation ----

  // The planes a layout is drawn in: the screen's horizontal and vertical axes as components
  // of a point. Seen from ahead, the occupant's left (+y) is on the right of the screen.
  function projections(L) {
    if (L.dimensions === 2) return [{ axes: [0, 1], name: "" }];
    return [
      { axes: [0, 2], name: "side view (x forward, z up)" },
      { axes: [1, 2], name: "front view (seen from ahead: y to the right, z up)" }
    ];
  }

  function makeView(a, projection) {
    var fig = document.createElement("figure");
    var canvas = document.createElement("canvas");
    var cap = document.createElement("figcaption");
    canvas.width = VIEW.w;
    canvas.height = VIEW.h;
    cap.textContent = projection.name ? a.label + ": " + projection.name : a.label;
    fig.appendChild(cap);
    fig.appendChild(canvas);
    document.getElementById("views").appendChild(fig);
    var L = a.layout, h = projection.axes[0], vz = projection.axes[1];
    var at = function (g, i, c) { return g[L.scalars + L.dimensions * i + c]; };
    // One scale for every frame: the box of every point over the crash.
    var x0 = Infinity, x1 = -Infinity, z0 = Infinity, z1 = -Infinity;
    var tensionMax = 1, decelMax = 1;
    a.frames.forEach(function (g) {
      for (var i = 0; i < L.points.length; i++) {
        var x = at(g, i, h), z = at(g, i, vz);
        if (x === null || z === null) continue;
        x0 = Math.min(x0, x); x1 = Math.max(x1, x);
        z0 = Math.min(z0, z); z1 = Math.max(z1, z);
      }
      L.belts.forEach(function (b) {
        for (var k = 0; k < b.spans.length; k++) tensionMax = Math.max(tensionMax, g[b.tensions + k] || 0);
      });
    });
    a.deceleration.forEach(function (w) { decelMax = Math.max(decelMax, Math.abs(w || 0)); });
    return {
      a: a, canvas: canvas, ctx: canvas.getContext("2d"), frame: 0, axes: projection.axes,
      key: projection.axes.join(""), at: at,
      tensionMax: tensionMax, decelMax: decelMax, box: [x0, x1, z0, z1]
    };
  }

  // One scale for every view, so that the cases and the planes compare at a glance, and one box
  // for every view of a plane.
  function fitViews(vs) {
    var boxes = {};
    vs.forEach(function (v) {
      var b = boxes[v.key] || [Infinity, -Infinity, Infinity, -Infinity];
      boxes[v.key] = [Math.min(b[0], v.box[0]), Math.max(b[1], v.box[1]), Math.min(b[2], v.box[2]), Math.max(b[3], v.box[3])];
    });
    var top = 44; // room for the deceleration bar
    var s = Infinity;
    Object.keys(boxes).forEach(function (key) {
      var b = boxes[key];
      var pad = 0.08 * Math.max(b[1] - b[0], b[3] - b[2], 0.1);
      b = [b[0] - pad, b[1] + pad, b[2] - pad, b[3] + pad];
      boxes[key] = b;
      s = Math.min(s, VIEW.w / (b[1] - b[0]), (VIEW.h - top) / (b[3] - b[2]));
    });
    vs.forEach(function (v) {
      var b = boxes[v.key];
      var ox = (VIEW.w - s * (b[1] - b[0])) / 2, oy = top + (VIEW.h - top - s * (b[3] - b[2])) / 2;
      v.scale = s;
      v.px = function (x) { return ox + s * (x - b[0]); };
      v.pz = function (z) { return oy + s * (b[3] - z); };
    });
  }

  // Point i of frame g on the view's canvas.
  function screen(v, g, i) {
    return [v.px(v.at(g, i, v.axes[0])), v.pz(v.at(g, i, v.axes[1]))];
  }

  function drawView(v, k) {
    v.frame = k;
    var g = v.a.frames[k], L = v.a.layout, c = v.ctx, d = L.dimensions;
    c.clearRect(0, 0, VIEW.w, VIEW.h);
    var P = function (i) { return screen(v, g, i); };
    var line = function (pts, color, width, dash) {
      c.beginPath();
      c.setLineDash(dash || []);
      c.strokeStyle = color;
      c.lineWidth = width;
      c.lineCap = "round";
      c.lineJoin = "round";
      pts.forEach(function (p, j) { if (j === 0) c.moveTo(p[0], p[1]); else c.lineTo(p[0], p[1]); });
      c.stroke();
      c.setLineDash([]);
    };
    // The interior: each contact's surface once, a segment (planar) or a parallelogram from a
    // corner along two edges (spatial).
    var seen = {};
    L.contacts.forEach(function (ct) {
      var key = ct.surface.join(",");
      if (seen[key]) return;
      seen[key] = true;
      if (d === 2) {
        line([P(ct.surface[0]), P(ct.surface[1])], SURFACE, 4);
        return;
      }
      var corner = P(ct.surface[0]), e1 = P(ct.surface[1]), e2 = P(ct.surface[2]);
      var far = [e1[0] + e2[0] - corner[0], e1[1] + e2[1] - corner[1]];
      c.beginPath();
      [corner, e1, far, e2].forEach(function (p, j) { if (j === 0) c.moveTo(p[0], p[1]); else c.lineTo(p[0], p[1]); });
      c.closePath();
      c.fillStyle = "rgba(85, 85, 85, 0.12)";
      c.fill();
      line([corner, e1, far, e2, corner], SURFACE, 2);
    });
    // The bodies: the skeleton from the body's joint to its children's, or to its centre of
    // mass for a body without children; named points as dots.
    L.bodies.forEach(function (b) {
      var color = b.occupant ? OCCUPANT : OTHER;
      var from = P(b.joints[0]);
      var ends = b.joints.length > 1 ? b.joints.slice(1) : [b.com];
      ends.forEach(function (j) { line([from, P(j)], color, b.occupant ? 5 : 3); });
      b.points.forEach(function (i) { line([from, P(i)], color, 1); });
      dot(c, P(b.com), 3.5, color);
    });
    // The contact shapes, in their body's frame.
    L.contacts.forEach(function (ct) {
      var p = P(ct.center);
      var o = L.bodies[ct.body].orientation;
      c.beginPath();
      if (ct.shape.length === 1) {
        c.arc(p[0], p[1], v.scale * g[ct.shape[0]], 0, 2 * Math.PI);
      } else if (d === 2) {
        var angle = Math.atan2(g[o + 1], g[o]) + g[ct.shape[2]];
        c.ellipse(p[0], p[1], v.scale * g[ct.shape[0]], v.scale * g[ct.shape[1]], -angle, 0, 2 * Math.PI);
      } else {
        var e = outline(g.slice(o, o + 9), ct.shape.map(function (i) { return g[i]; }), v.axes);
        c.ellipse(p[0], p[1], v.scale * e[0], v.scale * e[1], -e[2], 0, 2 * Math.PI);
      }
      c.fillStyle = "rgba(31, 78, 156, 0.12)";
      c.fill();
      c.strokeStyle = OCCUPANT;
      c.lineWidth = 1.5;
      c.stroke();
    });
    L.springs.forEach(function (e) { line([P(e[0]), P(e[1])], "#2a9d8f", 1.5, [4, 3]); });
    // The belts, span by span: width by tension, the tension in kN beside the span.
    c.font = "11px sans-serif";
    L.belts.forEach(function (b) {
      for (var k = 0; k < b.spans.length; k++) {
        var last = k + 1 < b.spans.length ? b.spans[k + 1] : b.path.length - 1;
        var pts = b.path.slice(b.spans[k], last + 1).map(P);
        var tension = Math.max(0, g[b.tensions + k] || 0);
        line(pts, BELT, 3 + 7 * tension / v.tensionMax);
        var m = pts[Math.floor((pts.length - 1) / 2)], n = pts[Math.floor(pts.length / 2)];
        c.fillStyle = "#8a4000";
        c.fillText((tension / 1e3).toFixed(1) + " kN", (m[0] + n[0]) / 2 + 8, (m[1] + n[1]) / 2 - 6);
      }
      b.path.forEach(function (i) {
        if (L.points[i] === null) { var p = P(i); c.fillStyle = "#333"; c.fillRect(p[0] - 3, p[1] - 3, 6, 6); }
      });
    });
    // The vehicle's deceleration.
    var w = v.a.deceleration[k] || 0;
    c.fillStyle = "#eee";
    c.fillRect(10, 10, VIEW.w - 20, 14);
    c.fillStyle = "#c0392b";
    c.fillRect(10, 10, (VIEW.w - 20) * Math.min(1, Math.abs(w) / v.decelMax), 14);
    c.fillStyle = "#222";
    c.fillText("vehicle deceleration " + (w / 9.80665).toFixed(1) + " g   t = " + v.a.t[k].toFixed(1) + " ms", 12, 38);
  }

  // The outline of an ellipsoid with rotation R (row by row) and semi-axes s seen along the
  // plane of components `axes`: the ellipse x^T S^-1 x = 1 with S = P R D^2 R^T P^T, as its two
  // semi-axes (m) and the first one's angle from the plane's first axis (rad).
  function outline(R, s, axes) {
    var row = function (i) { return [0, 1, 2].map(function (j) { return R[3 * i + j] * s[j]; }); };
    var a = row(axes[0]), b = row(axes[1]);
    var dot3 = function (u, w) { return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]; };
    var s11 = dot3(a, a), s12 = dot3(a, b), s22 = dot3(b, b);
    var mean = (s11 + s22) / 2, r = Math.hypot((s11 - s22) / 2, s12);
    return [Math.sqrt(mean + r), Math.sqrt(Math.max(0, mean - r)), 0.5 * Math.atan2(2 * s12, s11 - s22)];
  }

  function dot(c, p, r, color) {
    c.beginPath();
    c.arc(p[0], p[1], r, 0, 2 * Math.PI);
    c.fillStyle = color;
    c.fill();
  }

  // The occupant's box on the page at the current frame (CSS pixels, from the page's origin).
  function occupantBox(v) {
    var g = v.a.frames[v.frame], L = v.a.layout, r = v.canvas.getBoundingClientRect();
    var box = [Infinity, Infinity, -Infinity, -Infinity];
    L.points.forEach(function (body, i) {
      if (body === null || !L.bodies[body].occupant) return;
      var p = screen(v, g, i);
      var x = r.left + window.scrollX + p[0], y = r.top + window.scrollY + p[1];
      box = [Math.min(box[0], x), Math.min(box[1], y), Math.max(box[2], x), Math.max(box[3], y)];
    });
    return box.map(function (b) { return Math.round(b); }).join(",");
  }

  // ---- the plots ----

  function makePlot(plot) {
    var fig = document.createElement("figure");
    var cap = document.createElement("figcaption");
    cap.textContent = plot.title;
    fig.appendChild(cap);
    var svg = el("svg", { width: PLOT.w, height: PLOT.h, viewBox: "0 0 " + PLOT.w + " " + PLOT.h });
    fig.appendChild(svg);
    document.getElementById("plots").appendChild(fig);
    var x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    plot.series.forEach(function (s) {
      s.t.forEach(function (t, i) {
        var y = s.y[i];
        if (t === null || y === null) return;
        x0 = Math.min(x0, t); x1 = Math.max(x1, t);
        y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      });
    });
    if (!(x1 > x0)) { x0 = 0; x1 = 1; }
    if (!(y1 > y0)) { y0 -= 1; y1 += 1; }
    var pad = 0.05 * (y1 - y0);
    y0 -= pad; y1 += pad;
    var W = PLOT.w - PLOT.left - PLOT.right, H = PLOT.h - PLOT.top - PLOT.bottom;
    var X = function (t) { return PLOT.left + W * (t - x0) / (x1 - x0); };
    var Y = function (y) { return PLOT.top + H * (y1 - y) / (y1 - y0); };
    svg.appendChild(el("rect", { x: PLOT.left, y: PLOT.top, width: W, height: H, fill: "none", stroke: "#999" }));
    ticks(x0, x1).forEach(function (t) {
      svg.appendChild(el("line", { x1: X(t), x2: X(t), y1: PLOT.top + H, y2: PLOT.top + H + 4, stroke: "#999" }));
      svg.appendChild(text(X(t), PLOT.top + H + 15, fmt(t), "middle"));
    });
    ticks(y0, y1).forEach(function (y) {
      svg.appendChild(el("line", { x1: PLOT.left, x2: PLOT.left + W, y1: Y(y), y2: Y(y), stroke: "#eee" }));
      svg.appendChild(text(PLOT.left - 4, Y(y) + 4, fmt(y), "end"));
    });
    svg.appendChild(text(PLOT.left + W / 2, PLOT.h - 4, "t [ms]", "middle"));
    var ylabel = text(12, PLOT.top + H / 2, plot.y_label, "middle");
    ylabel.setAttribute("transform", "rotate(-90 12 " + (PLOT.top + H / 2) + ")");
    svg.appendChild(ylabel);
    var legend = el("rect", { x: PLOT.left + W - 154, y: PLOT.top + 2, width: 152, height: 13 * plot.series.length + 4, fill: "#fff", "fill-opacity": 0.85, stroke: "#ddd" });
    plot.series.forEach(function (s, j) {
      var pts = [];
      s.t.forEach(function (t, i) {
        if (t !== null && s.y[i] !== null) pts.push(X(t).toFixed(1) + "," + Y(s.y[i]).toFixed(1));
      });
      var color = COLORS[j % COLORS.length];
      var attrs = { points: pts.join(" "), fill: "none", stroke: color, "stroke-width": 1.5 };
      if (s.dashed) attrs["stroke-dasharray"] = "6 4";
      svg.appendChild(el("polyline", attrs));
    });
    svg.appendChild(legend);
    plot.series.forEach(function (s, j) {
      var color = COLORS[j % COLORS.length];
      var ly = PLOT.top + 12 + 13 * j;
      svg.appendChild(el("line", { x1: PLOT.left + W - 150, x2: PLOT.left + W - 130, y1: ly - 4, y2: ly - 4, stroke: color, "stroke-width": 2, "stroke-dasharray": s.dashed ? "6 4" : "none" }));
      svg.appendChild(text(PLOT.left + W - 126, ly, s.label, "start"));
    });
    var cursor = el("line", { "class": "cursor", x1: X(x0), x2: X(x0), y1: PLOT.top, y2: PLOT.top + H, stroke: "#000", "stroke-width": 1 });
    svg.appendChild(cursor);
    return { cursor: cursor, X: X, x0: x0, x1: x1 };
  }

  function moveCursor(p, t) {
    var x = p.X(Math.max(p.x0, Math.min(p.x1, t))).toFixed(1);
    p.cursor.setAttribute("x1", x);
    p.cursor.setAttribute("x2", x);
  }

  function ticks(a, b) {
    var raw = (b - a) / 5, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    var step = [1, 2, 5, 10].map(function (m) { return m * mag; }).filter(function (s) { return s >= raw; })[0];
    var out = [];
    for (var t = Math.ceil(a / step) * step; t <= b + 1e-9 * step; t += step) out.push(Math.abs(t) < 1e-12 * step ? 0 : t);
    return out;
  }

  function fmt(v) {
    var a = Math.abs(v);
    return a >= 1e4 || (a < 1e-2 && a > 0) ? v.toExponential(1) : String(Math.round(v * 1000) / 1000);
  }

  function el(name, attrs) {
    var e = document.createElementNS(SVGNS, name);
    Object.keys(attrs).forEach(function (k) { e.setAttribute(k, attrs[k]); });
    return e;
  }

  function text(x, y, s, anchor) {
    var e = el("text", { x: x, y: y, "text-anchor": anchor });
    e.textContent = s;
    return e;
  }

  // ---- the test hook's status ----

  function writeStatus() {
    status.setAttribute("data-state", errors.length ? "error" : "ready");
    status.setAttribute("data-errors", errors.join(" | "));
    if (typeof state === "undefined" || !views || !plots) return;
    status.setAttribute("data-time", String(state.t));
    status.setAttribute("data-views", String(views.length));
    status.setAttribute("data-plots", String(plots.length));
    status.setAttribute("data-cursor-x", plots.length ? plots[0].cursor.getAttribute("x1") : "");
    status.setAttribute("data-frame", views.length ? String(views[0].frame) : "");
    status.setAttribute("data-occupant-boxes", views.map(occupantBox).join(";"));
  }
})();
