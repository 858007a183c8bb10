// modik view: a chain following its path, drawn in perspective on a 2-D
// canvas. The data is the JSON block `modik-data` of the page (written by
// the modik-view crate); this script reads nothing else and makes no
// network request.
//
// URL fragment `#frames=0,50`: draw those slider positions in turn, stay
// paused at the last, and record on <body> `data-frames-drawn` (the
// positions drawn) and `data-errors` (script errors, 0 when none), so a
// headless browser can check the page.
"use strict";

(function () {
  const body = document.body;
  const errors = [];
  function recordError(message) {
    errors.push(String(message));
    body.setAttribute("data-errors", String(errors.length));
    const box = document.getElementById("errors");
    if (box) box.textContent = errors.join("\n");
  }
  body.setAttribute("data-errors", "0");
  window.onerror = function (message, source, line) {
    recordError(message + (line ? " (line " + line + ")" : ""));
  };
  window.addEventListener("unhandledrejection", function (event) {
    recordError("unhandled rejection: " + event.reason);
  });

  const data = JSON.parse(document.getElementById("modik-data").textContent);
  const dof = data.joints.length;
  const count = data.drawn.length;

  // ---- vectors --------------------------------------------------------
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [
    a[1] * b[2] - a[2] * b[1],
    a[2] * b[0] - a[0] * b[2],
    a[0] * b[1] - a[1] * b[0],
  ];
  const norm = (a) => Math.sqrt(dot(a, a));
  const unit = (a) => {
    const n = norm(a);
    return n > 0 ? scale(a, 1 / n) : [0, 0, 1];
  };
  const at = (array, i) => [array[3 * i], array[3 * i + 1], array[3 * i + 2]];

  // ---- the scene's size -----------------------------------------------
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  function include(array) {
    for (let i = 0; i + 2 < array.length; i += 3) {
      for (let c = 0; c < 3; c++) {
        lo[c] = Math.min(lo[c], array[i + c]);
        hi[c] = Math.max(hi[c], array[i + c]);
      }
    }
  }
  include(data.path);
  include(data.tool);
  include(data.points);
  include([0, 0, 0]);
  const centre = scale(add(lo, hi), 0.5);
  const radius = Math.max(norm(sub(hi, lo)) / 2, 1e-6);
  // A grid step of 1, 2 or 5 times a power of ten, about a fifth of the
  // scene's radius.
  const gridStep = (function () {
    const raw = radius / 5;
    const power = Math.pow(10, Math.floor(Math.log10(raw)));
    const m = raw / power;
    return power * (m < 1.5 ? 1 : m < 3.5 ? 2 : 5);
  })();
  const jointSize = radius * 0.08;

  // ---- the camera ------------------------------------------------------
  const canvas = document.getElementById("scene");
  const ctx = canvas.getContext("2d");
  const camera = { yaw: -2.3, pitch: 0.45, distance: radius * 3.2, target: centre.slice() };
  let view = null;

  function resize() {
    const ratio = window.devicePixelRatio || 1;
    const rect = canvas.getBoundingClientRect();
    canvas.width = Math.max(1, Math.round(rect.width * ratio));
    canvas.height = Math.max(1, Math.round(rect.height * ratio));
  }

  function setView() {
    const cp = Math.cos(camera.pitch);
    const offset = scale(
      [cp * Math.cos(camera.yaw), cp * Math.sin(camera.yaw), Math.sin(camera.pitch)],
      camera.distance
    );
    const eye = add(camera.target, offset);
    const forward = unit(sub(camera.target, eye));
    const right = unit(cross(forward, [0, 0, 1]));
    const up = cross(right, forward);
    const focal = 0.5 * Math.min(canvas.width, canvas.height) / Math.tan(0.35);
    view = { eye, forward, right, up, focal, near: camera.distance * 1e-3 };
  }

  // A point in camera coordinates: [right, up, depth].
  function toCamera(p) {
    const d = sub(p, view.eye);
    return [dot(d, view.right), dot(d, view.up), dot(d, view.forward)];
  }
  function toScreen(c) {
    const s = view.focal / c[2];
    return [canvas.width / 2 + s * c[0], canvas.height / 2 - s * c[1]];
  }
  // The visible part of a segment, in screen coordinates, or null.
  function segment(a, b) {
    let ca = toCamera(a);
    let cb = toCamera(b);
    const near = view.near;
    if (ca[2] < near && cb[2] < near) return null;
    if (ca[2] < near || cb[2] < near) {
      const t = (near - ca[2]) / (cb[2] - ca[2]);
      const cut = add(ca, scale(sub(cb, ca), t));
      if (ca[2] < near) ca = cut;
      else cb = cut;
    }
    return [toScreen(ca), toScreen(cb)];
  }
  function line(a, b, colour, width) {
    const s = segment(a, b);
    if (!s) return;
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.moveTo(s[0][0], s[0][1]);
    ctx.lineTo(s[1][0], s[1][1]);
    ctx.stroke();
  }
  function dot2(p, colour, size) {
    const c = toCamera(p);
    if (c[2] < view.near) return;
    const s = toScreen(c);
    ctx.fillStyle = colour;
    ctx.beginPath();
    ctx.arc(s[0], s[1], size, 0, 2 * Math.PI);
    ctx.fill();
  }
  // A polyline through every point of `array` (3 numbers a point) up to
  // `last`, coloured per segment by `colourOf(j)` for the segment that
  // ends at point j.
  function polyline(array, last, colourOf, width) {
    const pixels = canvas.width / 1000;
    ctx.lineWidth = width * pixels;
    ctx.lineJoin = "round";
    let colour = null;
    let open = false;
    for (let j = 1; j <= last; j++) {
      const s = segment(at(array, j - 1), at(array, j));
      const c = colourOf(j);
      if (!s) {
        open = false;
        continue;
      }
      if (c !== colour || !open) {
        if (open) ctx.stroke();
        colour = c;
        ctx.strokeStyle = c;
        ctx.beginPath();
        ctx.moveTo(s[0][0], s[0][1]);
        open = true;
      }
      ctx.lineTo(s[1][0], s[1][1]);
    }
    if (open) ctx.stroke();
  }

  // ---- drawing ----------------------------------------------------------
  const colours = {
    grid: "#d8d8d8",
    path: "#2e6fd8",
    tool: "#1e9e50",
    off: "#d62f2f",
    link: "#333333",
    prismatic: "#e08a1e",
    rail: "rgba(224, 138, 30, 0.35)",
    revolute: "rgba(140, 70, 200, 0.45)",
    revoluteEdge: "#7a3fb5",
  };

  function drawGrid() {
    const pixels = canvas.width / 1000;
    const half = Math.ceil((radius * 1.4) / gridStep) * gridStep;
    const cx = Math.round(centre[0] / gridStep) * gridStep;
    const cy = Math.round(centre[1] / gridStep) * gridStep;
    const z = Math.min(0, lo[2]);
    for (let v = -half; v <= half + 1e-12; v += gridStep) {
      line([cx + v, cy - half, z], [cx + v, cy + half, z], colours.grid, pixels);
      line([cx - half, cy + v, z], [cx + half, cy + v, z], colours.grid, pixels);
    }
    const length = gridStep * 2;
    line([0, 0, 0], [length, 0, 0], "#e03c3c", 2.5 * pixels);
    line([0, 0, 0], [0, length, 0], "#2fa84f", 2.5 * pixels);
    line([0, 0, 0], [0, 0, length], "#2f6fe0", 2.5 * pixels);
  }

  // A disc of the given radius about `axis` at `centre`.
  function disc(centrePoint, axis, r) {
    const a = unit(axis);
    const helper = Math.abs(a[2]) < 0.9 ? [0, 0, 1] : [1, 0, 0];
    const u = unit(cross(a, helper));
    const v = cross(a, u);
    ctx.beginPath();
    let started = false;
    for (let i = 0; i <= 32; i++) {
      const t = (2 * Math.PI * i) / 32;
      const p = add(centrePoint, add(scale(u, r * Math.cos(t)), scale(v, r * Math.sin(t))));
      const c = toCamera(p);
      if (c[2] < view.near) return;
      const s = toScreen(c);
      if (started) ctx.lineTo(s[0], s[1]);
      else ctx.moveTo(s[0], s[1]);
      started = true;
    }
    ctx.fillStyle = colours.revolute;
    ctx.fill();
    ctx.strokeStyle = colours.revoluteEdge;
    ctx.lineWidth = canvas.width / 1000;
    ctx.stroke();
  }

  function drawRobot(j) {
    const pixels = canvas.width / 1000;
    const base = j * data.skeleton;
    const joint = (i) => ({
      info: data.joints[i],
      origin: at(data.origins, j * dof + i),
      axis: at(data.axes, j * dof + i),
      q: data.q[j * dof + i],
    });
    // Each slide's rail over its range, faint, under everything else.
    for (let i = 0; i < dof; i++) {
      const { info, origin, axis, q } = joint(i);
      if (info.kind !== "prismatic" || !info.limits) continue;
      const zero = sub(origin, scale(axis, q));
      const [from, to] = info.limits;
      line(add(zero, scale(axis, from)), add(zero, scale(axis, to)), colours.rail, 2 * pixels);
    }
    for (let i = 1; i < data.skeleton; i++) {
      line(at(data.points, base + i - 1), at(data.points, base + i), colours.link, 5 * pixels);
    }
    for (let i = 0; i < dof; i++) {
      const { info, origin, axis } = joint(i);
      if (info.kind === "prismatic") {
        // The slide's carriage: a bar along its axis where it stands.
        const half = scale(axis, jointSize);
        line(sub(origin, half), add(origin, half), colours.prismatic, 9 * pixels);
      } else {
        disc(origin, axis, jointSize);
        const half = scale(axis, jointSize * 0.8);
        line(sub(origin, half), add(origin, half), colours.revoluteEdge, 2 * pixels);
      }
    }
    dot2(at(data.points, base), colours.link, 6 * pixels);
    const tool = at(data.points, base + data.skeleton - 1);
    dot2(tool, data.off[j] ? colours.off : colours.tool, 7 * pixels);
  }

  function draw(j) {
    setView();
    ctx.fillStyle = "#fafafa";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    drawGrid();
    polyline(data.path, count - 1, () => colours.path, 1.5);
    polyline(data.tool, j, (k) => (data.off[k] ? colours.off : colours.tool), 3);
    drawRobot(j);
  }

  // ---- the panel --------------------------------------------------------
  function cell(row, text, className) {
    const td = document.createElement("td");
    td.textContent = text;
    if (className) td.className = className;
    row.appendChild(td);
    return td;
  }
  function fillTable(table, rows) {
    table.textContent = "";
    for (const r of rows) {
      const tr = document.createElement("tr");
      if (r.value === "") {
        tr.className = "heading";
        cell(tr, r.label).colSpan = 2;
      } else {
        cell(tr, r.label);
        cell(tr, r.value, r.className);
      }
      table.appendChild(tr);
    }
  }
  const fmt = (v) => {
    const a = Math.abs(v);
    if (v === 0) return "0";
    return a >= 1e-3 && a < 1e5 ? v.toFixed(4) : v.toExponential(3);
  };
  document.getElementById("title").textContent = data.title;
  fillTable(document.getElementById("static"), data.panel);
  const offNote =
    data.off_path === 0
      ? "Every sample is on the path (error ≤ " + fmt(data.tolerance_m) + " m)"
      : data.off_path + " of " + data.samples + " samples are off the path (error > " +
        fmt(data.tolerance_m) + " m), the first at sample " + data.first_off_path +
        "; drawn in red";
  document.getElementById("note").textContent =
    (count < data.samples
      ? "Drawing " + count + " of " + data.samples + " samples, evenly spread (about one in " +
        Math.round(data.samples / count) + "); the off-path colouring counts every sample. "
      : "Drawing all " + data.samples + " samples. ") + offNote + ".";

  function showSample(j) {
    const k = data.drawn[j];
    const rows = [
      { label: "at sample", value: "" },
      { label: "sample", value: k + " of " + data.samples },
    ];
    if (data.times) rows.push({ label: "t", value: fmt(data.times[j]) });
    rows.push({
      label: "error",
      value: fmt(data.error_m[j]) + " m",
      className: data.error_m[j] > data.tolerance_m ? "off" : "",
    });
    for (let i = 0; i < dof; i++) {
      const joint = data.joints[i];
      rows.push({ label: joint.name, value: fmt(data.q[j * dof + i]) + " " + joint.unit });
    }
    fillTable(document.getElementById("current"), rows);
  }

  // ---- controls ----------------------------------------------------------
  const slider = document.getElementById("slider");
  const playButton = document.getElementById("play");
  const speed = document.getElementById("speed");
  slider.max = String(count - 1);
  let current = 0;
  let playing = false;
  let position = 0;
  let last = null;

  function show(j) {
    current = Math.max(0, Math.min(count - 1, j));
    slider.value = String(current);
    draw(current);
    showSample(current);
  }
  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? "pause" : "play";
    last = null;
    if (on) window.requestAnimationFrame(tick);
  }
  // At 1× the whole run plays in ten seconds.
  function tick(now) {
    if (!playing) return;
    if (last !== null) {
      position += ((now - last) / 1000) * (count / 10) * Number(speed.value);
      if (position >= count) position = 0;
      show(Math.floor(position));
    }
    last = now;
    window.requestAnimationFrame(tick);
  }
  playButton.addEventListener("click", () => setPlaying(!playing));
  slider.addEventListener("input", () => {
    position = Number(slider.value);
    show(position);
  });

  let drag = null;
  canvas.addEventListener("mousedown", (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey };
    e.preventDefault();
  });
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  window.addEventListener("mouseup", () => (drag = null));
  window.addEventListener("mousemove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x;
    const dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) {
      const perPixel = (camera.distance / view.focal) * (window.devicePixelRatio || 1);
      camera.target = add(
        camera.target,
        add(scale(view.right, -dx * perPixel), scale(view.up, dy * perPixel))
      );
    } else {
      camera.yaw -= dx * 0.01;
      camera.pitch = Math.max(-1.5, Math.min(1.5, camera.pitch + dy * 0.01));
    }
    show(current);
  });
  canvas.addEventListener(
    "wheel",
    (e) => {
      camera.distance *= Math.exp(e.deltaY * 0.001);
      camera.distance = Math.max(radius * 1e-3, Math.min(radius * 1e3, camera.distance));
      show(current);
      e.preventDefault();
    },
    { passive: false }
  );
  window.addEventListener("resize", () => {
    resize();
    show(current);
  });

  // ---- start ----------------------------------------------------------------
  resize();
  const asked = /(?:^#|&)frames=([0-9,]+)/.exec(window.location.hash);
  if (asked) {
    const drawn = [];
    for (const text of asked[1].split(",").filter((t) => t !== "")) {
      const j = Number(text);
      if (!(j >= 0 && j < count)) throw new Error("frame " + text + " is not a slider position 0.." + (count - 1));
      show(j);
      drawn.push(j);
    }
    position = current;
    playButton.textContent = "play";
    body.setAttribute("data-frames-drawn", drawn.join(","));
  } else {
    show(0);
    setPlaying(true);
  }
  body.setAttribute("data-ready-ms", String(Math.round(performance.now())));
})();
