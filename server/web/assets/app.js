// legd live view: draws the frames legd pushes over /ws, top-down in the
// robot base frame (x ahead, y left), and sends the controls to /api/*.
// Each frame is a legd.v1.ViewFrame in proto JSON (proto/legd/v1/
// live_view.proto): the streams' own messages, so field names, enum names
// and 64-bit ids (strings) are the API's. window.legdView exposes the state
// for tests and for debugging in the browser console.
"use strict";

(function () {
  const canvas = document.getElementById("canvas");
  const ctx = canvas.getContext("2d");
  const TRAIL = 40;                    // positions kept per track
  // The secret legd put in this page (index.html); it comes with every
  // request to /api/, so that no other page can send one.
  let csrf = document.querySelector('meta[name="legd-csrf"]').content;
  const CLUSTER_COLOURS = ["#4fc3f7", "#ffb74d", "#81c784", "#ba68c8", "#e57373", "#fff176", "#4db6ac", "#f06292"];

  const view = {
    frames: 0,            // frames received
    latest: null,         // the latest frame
    drawn: null,          // the frame on screen (differs while paused)
    points: null,         // its scan points: {x, y, cluster} in the base frame
    paused: false,
    scale: 80,            // pixels per metre
    panX: 0, panY: 0,     // pixels
    trails: new Map(),    // track id -> [{x, y}] in the fixed frame
    token: sessionStorage.getItem("legd-token") || "",
    connected: false,
  };
  window.legdView = view;

  // World (base frame, metres) <-> canvas pixels: x ahead is up.
  function toScreen(x, y) {
    return [canvas.width / 2 + view.panX - y * view.scale, canvas.height / 2 + view.panY - x * view.scale];
  }
  function toWorld(px, py) {
    return [(canvas.height / 2 + view.panY - py) / view.scale, (canvas.width / 2 + view.panX - px) / view.scale];
  }
  // For tests: where a base-frame point is, in CSS pixels of the canvas.
  view.screenOf = function (x, y) {
    const [px, py] = toScreen(x, y);
    const ratio = canvas.width / canvas.clientWidth;
    return { x: px / ratio, y: py / ratio };
  };

  function resize() {
    const ratio = window.devicePixelRatio || 1;
    canvas.width = Math.round(canvas.clientWidth * ratio);
    canvas.height = Math.round(canvas.clientHeight * ratio);
    draw();
  }
  window.addEventListener("resize", resize);

  // An enum value's name without its type's prefix: "LOCKED" for
  // "LOCK_STATE_LOCKED".
  const short = (value, prefix) => (value.startsWith(prefix) ? value.slice(prefix.length) : value);

  // Fixed frame <-> base frame, through the robot's pose in the frame.
  function baseToFixed(pose, x, y) {
    const c = Math.cos(pose.yaw_rad), s = Math.sin(pose.yaw_rad);
    return { x: pose.x_m + c * x - s * y, y: pose.y_m + s * x + c * y };
  }
  function fixedToBase(pose, p) {
    const c = Math.cos(pose.yaw_rad), s = Math.sin(pose.yaw_rad), dx = p.x - pose.x_m, dy = p.y - pose.y_m;
    return [c * dx + s * dy, -s * dx + c * dy];
  }

  // The little-endian words the frame packs in base64 (ViewScan.ranges,
  // .beam_cluster).
  function words(base64) {
    const text = atob(base64), bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
    return new DataView(bytes.buffer);
  }

  // Every LiDAR's valid readings as points on the base, with the cluster of
  // each (-1: none).
  function scanPoints(f) {
    const pts = { x: [], y: [], cluster: [] };
    for (const { scan, on_base: m, ranges: packed, beam_cluster: packedClusters } of f.scans) {
      const c = Math.cos(m.yaw_rad), s = Math.sin(m.yaw_rad);
      const ranges = words(packed), clusters = words(packedClusters);
      for (let i = 0; i < ranges.byteLength / 4; i++) {
        const r = ranges.getFloat32(4 * i, true);  // NaN: missing, Infinity: no echo
        if (!(r > scan.range_min_m && r < scan.range_max_m)) continue;
        const a = scan.angle_min_rad + i * scan.angle_increment_rad, px = r * Math.cos(a), py = r * Math.sin(a);
        pts.x.push(m.x_m + c * px - s * py);
        pts.y.push(m.y_m + s * px + c * py);
        pts.cluster.push(clusters.byteLength ? clusters.getInt32(4 * i, true) : -1);
      }
    }
    return pts;
  }
  function show(f) {
    view.drawn = f;
    view.points = scanPoints(f);
    draw();
    panel(f);
  }

  function onFrame(f) {
    view.frames += 1;
    view.latest = f;
    const alive = new Set();
    for (const t of f.tracks.tracks) {
      alive.add(t.id);
      const trail = view.trails.get(t.id) || [];
      trail.push(baseToFixed(f.pose, t.x_m, t.y_m));
      if (trail.length > TRAIL) trail.shift();
      view.trails.set(t.id, trail);
    }
    for (const id of [...view.trails.keys()]) if (!alive.has(id)) view.trails.delete(id);
    if (!view.paused) show(f);
  }

  function line(x0, y0, x1, y1) {
    const [a, b] = toScreen(x0, y0), [c, d] = toScreen(x1, y1);
    ctx.beginPath(); ctx.moveTo(a, b); ctx.lineTo(c, d); ctx.stroke();
  }
  function circle(x, y, r, fill) {
    const [px, py] = toScreen(x, y);
    ctx.beginPath(); ctx.arc(px, py, r, 0, 2 * Math.PI);
    if (fill) ctx.fill(); else ctx.stroke();
  }

  function drawGrid() {
    const [x0, y0] = toWorld(canvas.width, canvas.height), [x1, y1] = toWorld(0, 0);
    const step = view.scale > 40 ? 1 : 5;
    ctx.lineWidth = 1;
    for (let gx = Math.floor(x0 / step) * step; gx <= x1; gx += step) {
      ctx.strokeStyle = gx === 0 ? "#555" : "#262626"; line(gx, y0, gx, y1);
    }
    for (let gy = Math.floor(y0 / step) * step; gy <= y1; gy += step) {
      ctx.strokeStyle = gy === 0 ? "#555" : "#262626"; line(x0, gy, x1, gy);
    }
    ctx.fillStyle = "#666"; ctx.font = `${11 * (window.devicePixelRatio || 1)}px sans-serif`;
    const [lx, ly] = toScreen(step, 0);
    ctx.fillText(`${step} m`, lx + 4, ly - 4);
  }

  function drawRobot(f) {
    const g = f.geometry;
    // Safe distance L_s.
    ctx.strokeStyle = "#3a6"; ctx.setLineDash([6, 6]); ctx.lineWidth = 1.5;
    const [cx, cy] = toScreen(0, 0);
    ctx.beginPath(); ctx.arc(cx, cy, g.safe_distance_m * view.scale, 0, 2 * Math.PI); ctx.stroke();
    ctx.setLineDash([]);
    // Stop zone: the circular footprint widened by the margin; red while
    // something slows, stops or diverts the robot.
    const reason = short(f.setpoint.limit_reason, "LIMIT_REASON_");
    ctx.strokeStyle = reason === "OBSTACLE" || reason === "SLOW_DOWN" || reason === "DETOUR" ? "#e53" : "#a83";
    ctx.beginPath(); ctx.arc(cx, cy, (g.footprint_radius_m + g.stop_margin_m) * view.scale, 0, 2 * Math.PI); ctx.stroke();
    // The robot: a triangle pointing ahead.
    ctx.fillStyle = "#ddd";
    const [p0x, p0y] = toScreen(0.25, 0), [p1x, p1y] = toScreen(-0.15, 0.15), [p2x, p2y] = toScreen(-0.15, -0.15);
    ctx.beginPath(); ctx.moveTo(p0x, p0y); ctx.lineTo(p1x, p1y); ctx.lineTo(p2x, p2y); ctx.closePath(); ctx.fill();
  }

  function draw() {
    ctx.fillStyle = "#111"; ctx.fillRect(0, 0, canvas.width, canvas.height);
    drawGrid();
    const f = view.drawn;
    if (!f) return;
    const dpr = window.devicePixelRatio || 1;
    drawRobot(f);
    // Scan points, coloured by cluster (grey: no cluster).
    const pts = view.points;
    for (let i = 0; i < pts.x.length; i++) {
      const c = pts.cluster[i];
      ctx.fillStyle = c < 0 ? "#777" : CLUSTER_COLOURS[c % CLUSTER_COLOURS.length];
      const [px, py] = toScreen(pts.x[i], pts.y[i]);
      ctx.fillRect(px - dpr, py - dpr, 2 * dpr, 2 * dpr);
    }
    // Leg clusters with their score.
    ctx.font = `${10 * dpr}px sans-serif`;
    for (const c of f.clusters.clusters) {
      if (!c.is_leg && c.score < 0.2) continue;
      ctx.strokeStyle = c.is_leg ? "#4fc3f7" : "#555"; ctx.lineWidth = dpr;
      circle(c.x_m, c.y_m, 0.1 * view.scale, false);
      ctx.fillStyle = c.is_leg ? "#4fc3f7" : "#777";
      const [px, py] = toScreen(c.x_m, c.y_m);
      ctx.fillText(c.score.toFixed(2), px + 0.11 * view.scale, py + 4 * dpr);
    }
    // Tracks: trail, velocity arrow, id.
    const l = f.lock, lockState = short(l.state, "LOCK_STATE_");
    for (const t of f.tracks.tracks) {
      const trail = view.trails.get(t.id) || [];
      ctx.strokeStyle = "#8a8"; ctx.lineWidth = dpr;
      ctx.beginPath();
      trail.forEach((p, k) => {
        const [bx, by] = fixedToBase(f.pose, p), [px, py] = toScreen(bx, by);
        if (k === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
      });
      ctx.stroke();
      const locked = l.track_id === t.id && lockState !== "UNLOCKED";
      ctx.fillStyle = locked ? "#ff5252" : t.state === "TRACK_STATE_OCCLUDED" ? "#777" : "#66bb6a";
      circle(t.x_m, t.y_m, (locked ? 9 : 7) * dpr, true);
      ctx.strokeStyle = ctx.fillStyle; ctx.lineWidth = 2 * dpr;
      line(t.x_m, t.y_m, t.x_m + t.vx_mps, t.y_m + t.vy_mps);
      ctx.fillStyle = "#fff"; ctx.font = `bold ${11 * dpr}px sans-serif`;
      const [px, py] = toScreen(t.x_m, t.y_m);
      ctx.fillText(`#${t.id}`, px + 10 * dpr, py - 8 * dpr);
    }
    // The target and its gates: L_p as a circle of allowed displacement.
    if (hasTarget(l)) {
      ctx.strokeStyle = lockState === "LOCKED" ? "#ff5252" : "#ffa000"; ctx.lineWidth = 1.5 * dpr;
      ctx.setLineDash([4, 4]);
      circle(l.x_m, l.y_m, l.displacement_gate_m * view.scale, false);
      ctx.setLineDash([]);
      line(0, 0, l.x_m, l.y_m);
    }
  }

  // The lock has a place while it holds or predicts one.
  const hasTarget = (l) => ["LOCKED", "OCCLUDED", "SEARCHING"].includes(short(l.state, "LOCK_STATE_"));

  function rows(table, entries) {
    table.innerHTML = "";
    for (const [k, v] of entries) {
      const tr = table.insertRow();
      tr.insertCell().textContent = k;
      tr.insertCell().textContent = v;
    }
  }
  const fmt = (v, d = 2) => (typeof v === "number" && isFinite(v) ? v.toFixed(d) : "–");

  function panel(f) {
    const s = f.status;
    rows(document.getElementById("status"), [
      ["scan", `#${f.scan_sequence}`],
      ["scan rate", `${fmt(s.scan_rate_hz, 1)} Hz`],
      ["latency p50 / p99", `${fmt(s.latency_p50_ms)} / ${fmt(s.latency_p99_ms)} ms`],
      ["dropped frames", s.dropped_frames],
      ["people", f.tracks.tracks.length],
    ]);
    const l = f.lock;
    rows(document.getElementById("lock"), [
      ["state", short(l.state, "LOCK_STATE_") + (l.track_id !== "0" ? ` #${l.track_id}` : "")],
      ["range / bearing", hasTarget(l) ? `${fmt(l.range_m)} m / ${fmt(l.bearing_rad * 180 / Math.PI, 0)}°` : "–"],
      ["Δθ/Δt (gate)", `${fmt(l.bearing_rate_radps)} (${fmt(l.bearing_rate_gate_radps, 1)}) rad/s`],
      ["Lp (gate)", `${fmt(l.displacement_m)} (${fmt(l.displacement_gate_m)}) m`],
      ["last event", l.last_event ? `${short(l.last_event.kind, "LOCK_EVENT_KIND_")} #${l.last_event.track_id}` : "–"],
    ]);
    const sp = f.setpoint;
    rows(document.getElementById("setpoint"), [
      ["v / ω", `${fmt(sp.linear_mps)} m/s / ${fmt(sp.angular_radps)} rad/s`],
      ["left / right", `${fmt(sp.left_wheel_mps)} / ${fmt(sp.right_wheel_mps)} m/s`],
      ["limit", short(sp.limit_reason, "LIMIT_REASON_")],
      ["following", l.following_enabled ? "on" : "off"],
      ["e-stop", l.emergency_stop ? "SET" : "clear"],
    ]);
    const m = s.mot;
    rows(document.getElementById("mot"), m ? [
      ["MOTA", `${fmt(100 * m.mota, 1)} %`], ["MOTP", `${fmt(m.motp_m, 3)} m`],
      ["ground truth", m.ground_truth], ["matches", m.matches], ["misses", m.misses],
      ["false positives", m.false_positives], ["ID switches", m.id_switches],
    ] : [["", "no ground truth from this source"]]);
    rows(document.getElementById("components"),
      s.components.map((c) => [c.name, `${short(c.state, "COMPONENT_STATE_")} ${c.detail}`]));
    document.getElementById("follow").classList.toggle("on", l.following_enabled);
    document.getElementById("estop").textContent = l.emergency_stop ? "E-STOP (set)" : "E-STOP";
  }

  function message(text) { document.getElementById("message").textContent = text; }

  // The secret in a fresh copy of the page: legd draws a new one when it
  // restarts, and a tab left open across the restart keeps working.
  async function freshSecret() {
    const r = await fetch("/", { cache: "no-store" });
    const page = new DOMParser().parseFromString(await r.text(), "text/html");
    const meta = page.querySelector('meta[name="legd-csrf"]');
    return meta ? meta.content : csrf;
  }

  // A POST to /api/, with the token when the page has one; asks for the
  // token once when legd wants it.
  async function post(path, body, retried) {
    const headers = { "Content-Type": "application/json", "X-Legd-Request": "1", "X-Legd-Csrf": csrf };
    if (view.token) headers.Authorization = `Bearer ${view.token}`;
    const r = await fetch(path, { method: "POST", headers, body: JSON.stringify(body || {}) });
    const reply = await r.json().catch(() => ({ ok: false, error: `HTTP ${r.status}` }));
    if (r.status === 401) {
      const t = window.prompt("This legd needs its access token:");
      if (t) { view.token = t; sessionStorage.setItem("legd-token", t); return post(path, body, retried); }
    }
    if (r.status === 403 && !retried) {
      const fresh = await freshSecret().catch(() => csrf);
      if (fresh !== csrf) { csrf = fresh; return post(path, body, true); }
    }
    return { status: r.status, reply };
  }

  // Controls go through the same authorization as the RPCs.
  async function control(path, body) {
    const { status, reply } = await post(path, body);
    message(reply.ok ? "" : reply.error);
    view.lastControl = { path, status, reply };
    return reply;
  }
  view.control = control;

  document.getElementById("pause").onclick = (e) => {
    view.paused = !view.paused;
    e.target.textContent = view.paused ? "Resume" : "Pause";
    if (!view.paused && view.latest) show(view.latest);
  };
  document.getElementById("reset").onclick = () => { view.panX = view.panY = 0; view.scale = 80; draw(); };
  document.getElementById("follow").onclick = () =>
    control("/api/follow", { enabled: !(view.latest && view.latest.lock.following_enabled) });
  document.getElementById("release").onclick = () => control("/api/release");
  document.getElementById("estop").onclick = () => control("/api/estop", { reason: "live view button" });
  document.getElementById("estop-clear").onclick = () => control("/api/estop/clear");

  // Pan by dragging, zoom with the wheel around the pointer, click to lock.
  let drag = null;
  canvas.addEventListener("mousedown", (e) => { drag = { x: e.clientX, y: e.clientY, moved: false }; });
  window.addEventListener("mouseup", (e) => {
    if (drag && !drag.moved) clickAt(e);
    drag = null;
  });
  window.addEventListener("mousemove", (e) => {
    if (!drag) return;
    const ratio = canvas.width / canvas.clientWidth, dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
    if (drag.moved) { view.panX += dx * ratio; view.panY += dy * ratio; drag.x = e.clientX; drag.y = e.clientY; draw(); }
  });
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    const factor = Math.exp(-e.deltaY * 0.0015);
    view.scale = Math.min(800, Math.max(5, view.scale * factor));
    draw();
  }, { passive: false });

  function clickAt(e) {
    const f = view.drawn;
    if (!f) return;
    const rect = canvas.getBoundingClientRect(), ratio = canvas.width / canvas.clientWidth;
    const px = (e.clientX - rect.left) * ratio, py = (e.clientY - rect.top) * ratio;
    let best = null, bestD = 20 * ratio;
    for (const t of f.tracks.tracks) {
      const [tx, ty] = toScreen(t.x_m, t.y_m), d = Math.hypot(tx - px, ty - py);
      if (d < bestD) { best = t; bestD = d; }
    }
    if (best) control("/api/lock", { track_id: best.id });
  }

  // The stream opens with a single-use ticket, which the token (in a
  // header) buys: a WebSocket URL cannot carry a header, and the token
  // stays out of URLs, where logs and history would keep it.
  async function connect() {
    const state = document.getElementById("connection");
    const retry = (why) => {
      view.connected = false; state.textContent = `${why} — retrying`; state.className = "bad";
      setTimeout(connect, 1000);
    };
    let ticket;
    try {
      ticket = await post("/api/stream-ticket");
    } catch (e) {
      return retry("disconnected");
    }
    if (!ticket.reply.ok) {
      if (ticket.status !== 401) return retry(ticket.reply.error);
      state.textContent = "the live stream needs the access token: reload to enter it"; state.className = "bad";
      return;
    }
    const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws?ticket=${ticket.reply.ticket}`);
    ws.onopen = () => { view.connected = true; state.textContent = "live"; state.className = "good"; };
    ws.onmessage = (m) => onFrame(JSON.parse(m.data));
    ws.onclose = () => retry("disconnected");
  }

  resize();
  connect();
})();
