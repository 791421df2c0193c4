// stp replay page: plays an embedded recording back on a <canvas>.
// Data comes from the JSON block #stp-data (written by stp.sim.replay_html); this
// script loads nothing over the network. URL hash options (joined by '&'):
//   autoplay    start playing at once       speed=N   playback speed factor
//   loop        restart at the end          robot=o3  select our robot 3 (t7: their robot 7)
//   t=SECONDS   start at this time          probe     show the test probe line
// Probe elements (#status, #frame, #draws, #distinct, #checksum, #ballpx, #colours)
// let a headless browser test check that the page plays and draws; they are kept
// up to date always but shown only with the "probe" option (users do not need them).
(function () {
  "use strict";
  var D = JSON.parse(document.getElementById("stp-data").textContent);
  var H = D.header, F = H.field;
  var NO = H.own_ids.length, NT = H.opponent_ids.length;
  var BASE = 5, STRIDE = 4; // frame = [t, bx, by, poss, game, (x, y, heading, flags) * robots]
  var POSS = D.possession_names, GAME = D.game_names;
  var frames = D.frames, N = frames.length;
  var canvas = document.getElementById("field"), ctx = canvas.getContext("2d");
  var el = function (id) { return document.getElementById(id); };
  var halfL = F.length_m / 2, halfW = F.width_m / 2, run = F.runoff_m, margin = 0.3;
  var viewL = halfL + run + margin, viewW = halfW + run + margin;
  var k = Math.min(canvas.width / (2 * viewL), canvas.height / (2 * viewW));
  var ox = canvas.width / 2, oy = canvas.height / 2;
  var cur = 0, playing = false, speed = 1, loop = false, lastReal = null, simT = 0;
  var draws = 0, seen = {}, distinct = 0, selected = null;

  // world (x across, y along) -> canvas: our goal left, +y right, +x down (as the PNG)
  function cx(x, y) { return ox + y * k; }
  function cy(x, y) { return oy + x * k; }

  // annotations: carried forward from the last change at or before each frame
  var annAt = {}; // key "o3"/"t7" -> list of [frame, obj]
  D.annotations.forEach(function (a) {
    (annAt[a[1]] = annAt[a[1]] || []).push([a[0], a[2]]);
  });
  function annotation(key, f) {
    var lst = annAt[key];
    if (!lst) return null;
    var lo = 0, hi = lst.length - 1, best = null;
    while (lo <= hi) {
      var mid = (lo + hi) >> 1;
      if (lst[mid][0] <= f) { best = lst[mid][1]; lo = mid + 1; } else { hi = mid - 1; }
    }
    return best;
  }
  var ABBR = { Goalkeeper: "GK", AttackerMain: "AM", AttackerAssist: "AA", DefenderMain: "DM",
               DefenderAssist: "DA", Defender: "D" };
  function label(a) {
    if (!a) return null;
    if (typeof a.label === "string" && a.label) return a.label;
    if (typeof a.role !== "string" || !a.role) return null;
    if (ABBR[a.role]) return ABBR[a.role];
    var caps = a.role.replace(/[^A-Z]/g, "");
    return caps.length >= 2 ? caps : a.role.slice(0, 3);
  }

  function robot(fr, team, i) {
    var off = BASE + STRIDE * (team === "o" ? i : NO + i);
    var ids = team === "o" ? H.own_ids : H.opponent_ids;
    var fl = fr[off + 3];
    return { key: team + ids[i], id: ids[i], team: team, x: fr[off], y: fr[off + 1],
             h: fr[off + 2], active: (fl & 1) === 1, ball: (fl & 2) === 2 };
  }
  function robots(fr) {
    var out = [], i;
    for (i = 0; i < NO; i++) out.push(robot(fr, "o", i));
    for (i = 0; i < NT; i++) out.push(robot(fr, "t", i));
    return out;
  }

  function rect(x1, y1, x2, y2, fill, stroke) {
    // world rectangle with corners (x1, y1) and (x2, y2)
    var a = cx(x1, y1), b = cy(x1, y1), c = cx(x2, y2), d = cy(x2, y2);
    var l = Math.min(a, c), t = Math.min(b, d), w = Math.abs(c - a), h = Math.abs(d - b);
    if (fill) { ctx.fillStyle = fill; ctx.fillRect(l, t, w, h); }
    if (stroke) { ctx.strokeStyle = stroke; ctx.strokeRect(l, t, w, h); }
  }
  function circle(x, y, r, fill, stroke) {
    ctx.beginPath();
    ctx.arc(cx(x, y), cy(x, y), r * k, 0, 2 * Math.PI);
    if (fill) { ctx.fillStyle = fill; ctx.fill(); }
    if (stroke) { ctx.strokeStyle = stroke; ctx.stroke(); }
  }

  function drawField() {
    ctx.fillStyle = "#348a34";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    rect(-halfW, -halfL, halfW, halfL, "#3c9a3c", null);
    ctx.lineWidth = 2;
    rect(-halfW - run, -halfL - run, halfW + run, halfL + run, null, "#555");
    rect(-halfW, -halfL, halfW, halfL, null, "#fff");
    ctx.beginPath(); ctx.moveTo(cx(-halfW, 0), cy(-halfW, 0)); ctx.lineTo(cx(halfW, 0), cy(halfW, 0));
    ctx.stroke();
    circle(0, 0, F.centre_circle_radius_m, null, "#fff");
    circle(0, 0, 0.08, "#fff", null);
    [-1, 1].forEach(function (s) {
      var g = s * halfL;
      rect(-F.penalty_area_width_m / 2, g, F.penalty_area_width_m / 2, g - s * F.penalty_area_depth_m, null, "#fff");
      rect(-F.goal_area_width_m / 2, g, F.goal_area_width_m / 2, g - s * F.goal_area_depth_m, null, "#fff");
      rect(-F.goal_width_m / 2, g, F.goal_width_m / 2, g + s * F.goal_depth_m, "#ddd", "#fff");
      circle(0, g - s * (F.penalty_mark_distance_m || 3.0), 0.06, "#fff", null);
      circle(-F.goal_width_m / 2, g, 0.06, "#fff", null);
      circle(F.goal_width_m / 2, g, 0.06, "#fff", null);
    });
  }

  function zonePath(z) {
    ctx.beginPath();
    if (z.polygon) {
      z.polygon.forEach(function (p, i) {
        if (i === 0) ctx.moveTo(cx(p[0], p[1]), cy(p[0], p[1])); else ctx.lineTo(cx(p[0], p[1]), cy(p[0], p[1]));
      });
      ctx.closePath();
    } else {
      ctx.arc(cx(z.disc.center[0], z.disc.center[1]), cy(z.disc.center[0], z.disc.center[1]),
              z.disc.radius * k, 0, 2 * Math.PI);
    }
  }
  function drawZones(bound) {
    Object.keys(H.zones).forEach(function (name) {
      var z = H.zones[name], strong = bound[name];
      ctx.globalAlpha = strong ? 0.35 : 0.22;
      ctx.fillStyle = strong ? "#1f5fd1" : "#f2f2a0";
      zonePath(z); ctx.fill();
      ctx.globalAlpha = 0.9;
      var p = z.polygon ? z.polygon[0] : z.disc.center;
      var minx = Infinity, miny = Infinity;
      (z.polygon || [z.disc.center]).forEach(function (q) {
        minx = Math.min(minx, cx(q[0], q[1])); miny = Math.min(miny, cy(q[0], q[1]));
      });
      ctx.fillStyle = "#fff"; ctx.font = "bold 11px sans-serif"; ctx.textAlign = "left";
      ctx.fillText(name, minx + 4, miny + 13);
      ctx.globalAlpha = 1;
      void p;
    });
  }

  function drawRobot(r, a) {
    var s = 0.52 * k, px = cx(r.x, r.y), py = cy(r.x, r.y);
    var ang = Math.atan2(Math.cos(r.h), Math.sin(r.h));
    var col = r.team === "o" ? "#111" : "#d01919";
    ctx.save();
    ctx.translate(px, py); ctx.rotate(ang);
    ctx.fillStyle = col; ctx.fillRect(-s / 2, -s / 2, s, s);
    ctx.strokeStyle = r.key === selected ? "#ffea00" : "#fff";
    ctx.lineWidth = r.key === selected ? 3 : 1;
    ctx.strokeRect(-s / 2, -s / 2, s, s);
    ctx.strokeStyle = r.ball ? "#ff8c00" : "#fff"; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(0, 0); ctx.lineTo(s * 0.75, 0); ctx.stroke();
    ctx.restore();
    ctx.fillStyle = "#fff"; ctx.font = "9px sans-serif"; ctx.textAlign = "center";
    ctx.fillText(String(r.id), px, py + 3);
    var l = label(a);
    if (l) {
      ctx.font = "bold 13px sans-serif"; ctx.textAlign = "left";
      var w = ctx.measureText(l).width;
      ctx.fillStyle = "rgba(255,255,255,0.8)"; ctx.fillRect(px + 9, py - 24, w + 6, 16);
      ctx.fillStyle = col; ctx.fillText(l, px + 12, py - 11);
    }
  }
  function cross(x, y, col) {
    var px = cx(x, y), py = cy(x, y), d = 7;
    ctx.strokeStyle = col; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.moveTo(px - d, py - d); ctx.lineTo(px + d, py + d);
    ctx.moveTo(px + d, py - d); ctx.lineTo(px - d, py + d); ctx.stroke();
  }

  function recentEvent(t) {
    var best = null;
    for (var i = 0; i < D.events.length; i++) {
      var e = D.events[i];
      if (e.t <= t && t - e.t < 1.5) best = e;
    }
    return best;
  }
  function eventText(e) {
    var team = e.team ? " (" + e.team + ")" : (e.kind === "possession" ? " (nobody)" : "");
    return e.t.toFixed(2) + " s  " + e.kind + team +
      (e.robots.length ? " robots " + e.robots.join(", ") : "");
  }

  // positions between two recorded frames, so that sparse recordings play smoothly
  function interpolated(i, t) {
    var a = frames[i], b = frames[i + 1];
    if (!b || t <= a[0] || b[0] - a[0] > 0.25) return a;
    var u = Math.min(1, (t - a[0]) / (b[0] - a[0])), out = a.slice();
    out[0] = t; out[1] = a[1] + (b[1] - a[1]) * u; out[2] = a[2] + (b[2] - a[2]) * u;
    for (var off = BASE; off < a.length; off += STRIDE) {
      out[off] = a[off] + (b[off] - a[off]) * u;
      out[off + 1] = a[off + 1] + (b[off + 1] - a[off + 1]) * u;
      var dh = Math.atan2(Math.sin(b[off + 2] - a[off + 2]), Math.cos(b[off + 2] - a[off + 2]));
      out[off + 2] = a[off + 2] + dh * u;
    }
    return out;
  }

  // the timeline strip under the field: one tick per event, the current time as a bar
  var tl = document.getElementById("timeline"), tctx = tl.getContext("2d");
  var EVCOL = { goal: "#d4a000", shot: "#e41a1c", pass: "#1f5fd1", pass_completed: "#2ca02c",
                interception: "#9467bd", out: "#555", tackle: "#8c564b" };
  function tlx(t) {
    var t0 = frames[0][0], t1 = frames[N - 1][0];
    return t1 > t0 ? (t - t0) / (t1 - t0) * (tl.width - 2) + 1 : 1;
  }
  function drawTimeline(t) {
    tctx.clearRect(0, 0, tl.width, tl.height);
    D.events.forEach(function (e) {
      var c = EVCOL[e.kind];
      if (!c) return;  // captures, kicks and possession changes would crowd the strip
      tctx.fillStyle = c;
      tctx.fillRect(Math.round(tlx(e.t)) - 1, e.kind === "goal" ? 1 : 5, 3, e.kind === "goal" ? 16 : 10);
    });
    tctx.fillStyle = "rgba(0,0,0,0.7)";
    tctx.fillRect(Math.round(tlx(t)), 0, 2, tl.height);
  }
  tl.addEventListener("click", function (ev) {
    var b = tl.getBoundingClientRect(), u = (ev.clientX - b.left) / b.width;
    seekTime(frames[0][0] + u * (frames[N - 1][0] - frames[0][0]));
  });

  function draw() {
    var fr = playing ? interpolated(cur, simT) : frames[cur], rs = robots(fr), anns = {}, bound = {};
    rs.forEach(function (r) {
      var a = annotation(r.key, cur); anns[r.key] = a;
      if (a && typeof a.zone === "string" && r.team === "o") bound[a.zone] = true;
    });
    drawField();
    drawZones(bound);
    rs.forEach(function (r) {
      var a = anns[r.key];
      if (!a || typeof a.target_x !== "number" || typeof a.target_y !== "number") return;
      var col = a.role === "AttackerMain" ? "#e41a1c" : "#1f5fd1";
      ctx.setLineDash([2, 4]); ctx.lineWidth = 1; ctx.strokeStyle = col;
      ctx.beginPath(); ctx.moveTo(cx(r.x, r.y), cy(r.x, r.y));
      ctx.lineTo(cx(a.target_x, a.target_y), cy(a.target_x, a.target_y)); ctx.stroke();
      ctx.setLineDash([]);
      cross(a.target_x, a.target_y, col);
    });
    rs.forEach(function (r) { if (r.active) drawRobot(r, anns[r.key]); });
    ctx.lineWidth = 1;
    circle(fr[1], fr[2], 0.11 * 1.6, "#ff8c00", "#000");
    ctx.fillStyle = "#fff"; ctx.font = "12px sans-serif"; ctx.textAlign = "left";
    ctx.fillText("t = " + fr[0].toFixed(2) + " s   possession: " + POSS[fr[3]] + "   " + GAME[fr[4]],
                 8, canvas.height - 8);
    // banner: the run's OUTCOME once reached (stays up), else the LAST EVENT (for 1.5 s)
    var e = recentEvent(fr[0]), oc = D.outcome, text = null, bg = "rgba(0,0,0,0.55)";
    if (oc && fr[0] >= oc.t) {
      text = "OUTCOME: " + oc.name.toUpperCase() + " at " + oc.t.toFixed(2) + " s";
      bg = "rgba(120,0,90,0.75)";
    } else if (e) {
      text = "last event: " + e.kind + (e.team ? " (" + e.team + ")" : "");
    }
    el("banner").textContent = text || "";
    if (text) {
      ctx.font = "bold 20px sans-serif"; ctx.textAlign = "center";
      ctx.fillStyle = bg; ctx.fillRect(canvas.width / 2 - 200, 8, 400, 30);
      ctx.fillStyle = "#fff"; ctx.fillText(text, canvas.width / 2, 30);
    }
    drawTimeline(fr[0]);
    draws++;
    if (!seen[cur]) { seen[cur] = true; distinct++; }
    updatePanel(fr, rs, anns);
    probe();
  }

  var lastProbe = -1;
  function probe() {
    el("frame").textContent = String(cur);
    el("draws").textContent = String(draws);
    el("distinct").textContent = String(distinct);
    if (draws - lastProbe < 10 && lastProbe >= 0 && playing) return;
    lastProbe = draws;
    // a sparse pixel checksum, the number of ball-orange pixels, and distinct colours
    var img = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
    var sum = 0, orange = 0, cols = {}, ncols = 0;
    for (var i = 0; i < img.length; i += 4 * 3) {
      sum = (sum + img[i] * 3 + img[i + 1] * 5 + img[i + 2] * 7) % 1000000007;
      var r = img[i], g = img[i + 1], b = img[i + 2];
      if (r > 230 && g > 110 && g < 170 && b < 40) orange++;
      var c = (r >> 4) + "," + (g >> 4) + "," + (b >> 4);
      if (!cols[c]) { cols[c] = 1; ncols++; }
    }
    el("checksum").textContent = String(sum);
    el("ballpx").textContent = String(orange);
    el("colours").textContent = String(ncols);
  }

  function updatePanel(fr, rs, anns) {
    el("time").textContent = fr[0].toFixed(2) + " / " + frames[N - 1][0].toFixed(2) + " s";
    el("slider").value = String(cur);
    var tb = el("ann");
    while (tb.firstChild) tb.removeChild(tb.firstChild);
    var r = null;
    rs.forEach(function (q) { if (q.key === selected) r = q; });
    function row(k, v) {
      var tr = document.createElement("tr"), a = document.createElement("td"), b = document.createElement("td");
      a.textContent = k; b.textContent = v; tr.appendChild(a); tr.appendChild(b); tb.appendChild(tr);
    }
    if (!r) { row("(none)", "click a robot or pick one above"); return; }
    row("team", r.team === "o" ? "ours" : "theirs");
    row("id", String(r.id));
    row("position", "(" + r.x.toFixed(2) + ", " + r.y.toFixed(2) + ") m");
    row("heading", r.h.toFixed(2) + " rad");
    row("holds ball", r.ball ? "yes" : "no");
    row("active", r.active ? "yes" : "no");
    var a = anns[r.key];
    if (a) Object.keys(a).sort().forEach(function (k) { row(k, String(a[k])); });
    else row("annotations", "(none recorded)");
  }

  function eventsList() {
    var box = el("events");
    D.events.forEach(function (e, i) {
      var d = document.createElement("div");
      d.textContent = eventText(e);
      d.setAttribute("data-i", String(i));
      d.addEventListener("click", function () { seekTime(e.t); });
      box.appendChild(d);
    });
    if (!D.events.length) box.textContent = "(no events)";
  }
  var lastMarked = -2;
  function markEvents(t) {
    var box = el("events"), divs = box.children, latest = -1;
    for (var i = 0; i < divs.length && i < D.events.length; i++) {
      var past = D.events[i].t <= t;
      divs[i].className = past ? "past" : "";
      if (past) latest = i;
    }
    if (latest !== lastMarked && divs.length) {  // keep the latest event in view
      lastMarked = latest;
      var d = divs[Math.max(0, latest)];
      box.scrollTop = Math.max(0, d.offsetTop - box.offsetTop - box.clientHeight / 2);
    }
  }

  function frameAt(t) {
    var lo = 0, hi = N - 1;
    if (t <= frames[0][0]) return 0;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (frames[mid][0] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  function seekTime(t) { simT = t; cur = frameAt(t); markEvents(frames[cur][0]); draw(); }
  function seekFrame(i) { cur = Math.max(0, Math.min(N - 1, i)); simT = frames[cur][0]; markEvents(simT); draw(); }

  function setPlaying(p) {
    playing = p; lastReal = null;
    el("play").textContent = p ? "Pause" : "Play";
    el("status").textContent = p ? "playing" : (cur >= N - 1 ? "ended" : "paused");
    if (p) schedule();
  }
  function now() { return (window.performance && performance.now) ? performance.now() : Date.now(); }
  function schedule() { window.setTimeout(tick, 1000 / 60); }
  function tick() {
    if (!playing) return;
    var t = now();
    if (lastReal !== null) simT += (t - lastReal) / 1000 * speed;
    lastReal = t;
    var end = frames[N - 1][0];
    if (simT >= end) {
      if (loop) { simT = frames[0][0]; } else { simT = end; cur = N - 1; markEvents(end); draw(); setPlaying(false); return; }
    }
    var nf = frameAt(simT);
    if (nf !== cur) { cur = nf; markEvents(frames[cur][0]); }
    draw();
    schedule();
  }

  function fillRobotSelect() {
    var s = el("robot"), none = document.createElement("option");
    none.value = ""; none.textContent = "(none)"; s.appendChild(none);
    robots(frames[0]).forEach(function (r) {
      var o = document.createElement("option");
      o.value = r.key; o.textContent = (r.team === "o" ? "ours " : "theirs ") + r.id;
      s.appendChild(o);
    });
    s.addEventListener("change", function () { selected = s.value || null; draw(); });
  }
  function select(key) { selected = key; el("robot").value = key || ""; draw(); }

  canvas.addEventListener("click", function (ev) {
    var b = canvas.getBoundingClientRect();
    var px = (ev.clientX - b.left) * canvas.width / b.width, py = (ev.clientY - b.top) * canvas.height / b.height;
    var best = null, bestD = 0.6 * k;
    robots(frames[cur]).forEach(function (r) {
      var d = Math.hypot(cx(r.x, r.y) - px, cy(r.x, r.y) - py);
      if (d < bestD) { bestD = d; best = r.key; }
    });
    select(best);
  });
  el("play").addEventListener("click", function () {
    if (!playing && cur >= N - 1) seekFrame(0);
    setPlaying(!playing);
  });
  el("slider").addEventListener("input", function () { seekFrame(parseInt(el("slider").value, 10)); });
  el("speed").addEventListener("change", function () { speed = parseFloat(el("speed").value); });
  document.addEventListener("keydown", function (ev) {
    if (ev.key === " ") { ev.preventDefault(); el("play").click(); }
    else if (ev.key === "ArrowRight") seekFrame(cur + 1);
    else if (ev.key === "ArrowLeft") seekFrame(cur - 1);
  });

  el("title").innerHTML = "";
  var title = document.createElement("span");
  title.textContent = "stp replay · " + H.scenario + (H.seed === null ? "" : " · seed " + H.seed) +
    " · " + N + " frames · " + (frames[N - 1][0] - frames[0][0]).toFixed(2) + " s · " +
    D.events.length + " events · outcome: " +
    (D.outcome ? D.outcome.name + " at " + D.outcome.t.toFixed(2) + " s"
               : (D.outcome_known === false ? "unknown" : "none")) +
    (D.complete ? "" : " · INCOMPLETE RUN");
  el("title").appendChild(title);
  el("frames").textContent = String(N);
  el("slider").max = String(N - 1);
  fillRobotSelect();
  eventsList();

  var opts = {};
  (window.location.hash || "").replace(/^#/, "").split("&").forEach(function (p) {
    if (!p) return;
    var i = p.indexOf("=");
    if (i < 0) opts[p] = true; else opts[p.slice(0, i)] = decodeURIComponent(p.slice(i + 1));
  });
  if (opts.speed && isFinite(parseFloat(opts.speed)) && parseFloat(opts.speed) > 0) {
    speed = parseFloat(opts.speed);
    var sel = el("speed"), found = false;
    for (var i = 0; i < sel.options.length; i++) if (parseFloat(sel.options[i].value) === speed) { sel.selectedIndex = i; found = true; }
    if (!found) { var o = document.createElement("option"); o.value = String(speed); o.textContent = speed + "x"; sel.appendChild(o); sel.value = String(speed); }
  }
  loop = !!opts.loop;
  if (opts.probe) el("probe").hidden = false;
  if (typeof opts.robot === "string") selected = opts.robot;
  else {
    // default: our robot holding the AttackerMain role, if any
    robots(frames[0]).forEach(function (r) {
      var a = annotation(r.key, 0);
      if (!selected && a && a.role === "AttackerMain") selected = r.key;
    });
  }
  el("robot").value = selected || "";
  seekTime(opts.t ? parseFloat(opts.t) || 0 : frames[0][0]);
  el("status").textContent = "ready";
  if (opts.autoplay) setPlaying(true);
})();
