/* animate_html.c: a trajectory as one self-contained HTML page that plays the
 * motion on a canvas (rr_animate_write; `rootless animate` and `rootless plan
 * --animate` both use it). The page needs no network: the script and the
 * data are inline. */
#include <math.h>
#include <string.h>

#include "cli/cli.h"

/* the page before the data */
static const char *const page_head[] = {
    "<!DOCTYPE html>\n",
    "<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n",
    "<meta name=\"generator\" content=\"rootless animate\">\n",
    "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n",
    "<title>",
    NULL};

static const char *const page_style[] = {
    "</title>\n<style>\n",
    "html, body { margin: 0; padding: 0; background: #fff; font: 14px sans-serif; color: #222; }\n",
    "#view { display: block; }\n",
    "#controls { display: flex; gap: 12px; align-items: center; padding: 6px 10px;\n",
    "  border-top: 1px solid #ddd; background: #f6f6f6; height: 32px; }\n",
    "#slider { flex: 1; }\n",
    "#time { font-variant-numeric: tabular-nums; min-width: 11em; }\n",
    "#probe { display: none; }\n",
    "</style>\n</head>\n<body>\n",
    "<canvas id=\"view\" width=\"800\" height=\"600\"></canvas>\n",
    "<div id=\"controls\">\n",
    "  <button id=\"play\" type=\"button\">Pause</button>\n",
    "  <input id=\"slider\" type=\"range\" min=\"0\" max=\"10000\" step=\"1\" value=\"0\" ",
    "aria-label=\"time\">\n",
    "  <span id=\"time\">t = 0 s</span>\n",
    "  <label>speed <select id=\"speed\">\n",
    "    <option value=\"0.1\">0.1x</option><option value=\"0.25\">0.25x</option>\n",
    "    <option value=\"0.5\">0.5x</option><option value=\"1\" selected>1x</option>\n",
    "    <option value=\"2\">2x</option><option value=\"5\">5x</option>\n",
    "    <option value=\"10\">10x</option></select></label>\n",
    "  <label><input id=\"trail\" type=\"checkbox\" checked> trail</label>\n",
    "</div>\n",
    "<pre id=\"probe\"></pre>\n",
    "<script>\n",
    NULL};

/* the player: geometry of MODEL.md section 1, the view fitted to every frame */
static const char *const page_script[] = {
    "</script>\n<script>\n",
    "(function () {\n",
    "  'use strict';\n",
    "  var D = DATA, nj = D.nj, L = D.length, T = D.t, F = D.frames, S = nj + 3, nf = T.length;\n",
    "  var t0 = T[0], t1 = T[nf - 1], span = t1 - t0;\n",
    "  var C = { body: '#1f4fd0', joint: '#0b2a80', head: '#d0261f', trail: '#9aa0a6',\n",
    "            target: '#1a9e3a', start: '#555555', grid: '#e6e6e6' };\n",
    "  var canvas = document.getElementById('view'), ctx = canvas.getContext('2d');\n",
    "  var slider = document.getElementById('slider'), playBtn = document.getElementById('play');\n",
    "  var speedSel = document.getElementById('speed'), trailBox = document.getElementById('trail');\n",
    "  var timeLbl = document.getElementById('time'), probe = document.getElementById('probe');\n",
    "  var controls = document.getElementById('controls');\n",
    "  var state = new Float64Array(S), pts = new Float64Array(2 * (nj + 2));\n",
    "  var view = { scale: 1, ox: 0, oy: 0, w: 800, h: 600, dpr: 1 };\n",
    "  var t = t0, playing = true, speed = 1, frame = 0, last = null;\n",
    "  var q = new URLSearchParams(window.location.search);\n",
    "  if (q.has('t')) { t = Math.min(t1, Math.max(t0, parseFloat(q.get('t')) || 0)); playing = false; }\n",
    "  if (q.has('play')) playing = q.get('play') === '1';\n",
    "  if (q.has('speed')) { var sp = parseFloat(q.get('speed')); if (sp > 0) speed = sp; }\n",
    "  var fixed = { w: parseInt(q.get('w') || '0', 10), h: parseInt(q.get('h') || '0', 10) };\n",
    "\n",
    "  /* the joint positions p_0 (head tip) .. p_N of a state (x, y, phi, q...) */\n",
    "  function body(s, out) {\n",
    "    var x = s[0], y = s[1], phi = s[2];\n",
    "    out[0] = x; out[1] = y;\n",
    "    for (var i = 0; i <= nj; i++) {\n",
    "      x -= L[i] * Math.cos(phi); y -= L[i] * Math.sin(phi);\n",
    "      out[2 * i + 2] = x; out[2 * i + 3] = y;\n",
    "      if (i < nj) phi += s[3 + i];\n",
    "    }\n",
    "  }\n",
    "  /* the frame at or before time tt, and the state interpolated to tt */\n",
    "  function locate(tt) {\n",
    "    var lo = 0, hi = nf - 1;\n",
    "    while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (T[mid] <= tt) lo = mid; else hi = mid; }\n",
    "    return T[hi] <= tt ? hi : lo;\n",
    "  }\n",
    "  function stateAt(tt, out) {\n",
    "    var k = locate(tt), a = 0;\n",
    "    if (k < nf - 1) a = (tt - T[k]) / (T[k + 1] - T[k]);\n",
    "    for (var j = 0; j < S; j++) {\n",
    "      var v = F[k * S + j];\n",
    "      out[j] = a > 0 ? v + a * (F[(k + 1) * S + j] - v) : v;\n",
    "    }\n",
    "    return k;\n",
    "  }\n",
    "  /* the world box of every body (up to 4000 frames) and the target */\n",
    "  var box = [Infinity, Infinity, -Infinity, -Infinity];\n",
    "  function grow(x, y) { box[0] = Math.min(box[0], x); box[1] = Math.min(box[1], y);\n",
    "                        box[2] = Math.max(box[2], x); box[3] = Math.max(box[3], y); }\n",
    "  (function () {\n",
    "    var s = new Float64Array(S), step = Math.max(1, Math.floor(nf / 4000));\n",
    "    for (var k = 0; k < nf; k += step) {\n",
    "      for (var j = 0; j < S; j++) s[j] = F[k * S + j];\n",
    "      body(s, pts);\n",
    "      for (var i = 0; i < nj + 2; i++) grow(pts[2 * i], pts[2 * i + 1]);\n",
    "    }\n",
    "    if (D.target) {\n",
    "      var r = Math.max(D.target.position, 0), a = targetArrow();\n",
    "      grow(D.target.x - r, D.target.y - r); grow(D.target.x + r, D.target.y + r);\n",
    "      if (D.target.phi !== null) grow(D.target.x + a * Math.cos(D.target.phi), D.target.y + a * Math.sin(D.target.phi));\n",
    "    }\n",
    "  })();\n",
    "  function targetArrow() {\n",
    "    var total = 0; for (var i = 0; i <= nj; i++) total += L[i];\n",
    "    return Math.max(L[0], 0.1 * total, 1.5 * D.target.position);\n",
    "  }\n",
    "  /* fit the box into the canvas, equal scales, 6% margins */\n",
    "  function layout() {\n",
    "    var w = Math.max(200, window.innerWidth), h = Math.max(150, window.innerHeight - controls.offsetHeight);\n",
    "    if (fixed.w > 0) w = fixed.w;\n",
    "    if (fixed.h > 0) h = fixed.h;\n",
    "    var dpr = window.devicePixelRatio || 1;\n",
    "    canvas.style.width = w + 'px'; canvas.style.height = h + 'px';\n",
    "    canvas.width = Math.round(w * dpr); canvas.height = Math.round(h * dpr);\n",
    "    var bw = Math.max(box[2] - box[0], 1e-9), bh = Math.max(box[3] - box[1], 1e-9);\n",
    "    var scale = Math.min(w * 0.88 / bw, (h * 0.88 - 24) / bh);\n",
    "    view = { scale: scale, ox: w / 2 - scale * (box[0] + box[2]) / 2,\n",
    "             oy: (h + 24) / 2 + scale * (box[1] + box[3]) / 2, w: w, h: h, dpr: dpr };\n",
    "  }\n",
    "  function px(x) { return view.ox + view.scale * x; }\n",
    "  function py(y) { return view.oy - view.scale * y; }\n",
    "  /* grid lines at a round spacing, with its length as a label */\n",
    "  function grid() {\n",
    "    var raw = 80 / view.scale, p = Math.pow(10, Math.floor(Math.log10(raw))), g = p;\n",
    "    if (raw > 5 * p) g = 10 * p; else if (raw > 2 * p) g = 5 * p; else if (raw > p) g = 2 * p;\n",
    "    ctx.strokeStyle = C.grid; ctx.lineWidth = 1; ctx.beginPath();\n",
    "    var x0 = (0 - view.ox) / view.scale, x1 = (view.w - view.ox) / view.scale;\n",
    "    var y0 = (view.oy - view.h) / view.scale, y1 = view.oy / view.scale;\n",
    "    for (var x = Math.ceil(x0 / g) * g; x <= x1; x += g) { ctx.moveTo(px(x), 0); ctx.lineTo(px(x), view.h); }\n",
    "    for (var y = Math.ceil(y0 / g) * g; y <= y1; y += g) { ctx.moveTo(0, py(y)); ctx.lineTo(view.w, py(y)); }\n",
    "    ctx.stroke();\n",
    "    return g;\n",
    "  }\n",
    "  function drawTarget() {\n",
    "    var tg = D.target, a = targetArrow(), x = px(tg.x), y = py(tg.y), r = tg.position * view.scale;\n",
    "    ctx.strokeStyle = C.target; ctx.fillStyle = C.target; ctx.lineWidth = 3;\n",
    "    ctx.beginPath(); ctx.arc(x, y, Math.max(r, 4), 0, 2 * Math.PI); ctx.stroke();\n",
    "    if (tg.phi === null) return; /* any heading: the position alone */\n",
    "    var ex = px(tg.x + a * Math.cos(tg.phi)), ey = py(tg.y + a * Math.sin(tg.phi));\n",
    "    ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(ex, ey); ctx.stroke();\n",
    "    var hd = Math.atan2(ey - y, ex - x);\n",
    "    ctx.beginPath(); ctx.moveTo(ex, ey);\n",
    "    ctx.lineTo(ex - 12 * Math.cos(hd - 0.4), ey - 12 * Math.sin(hd - 0.4));\n",
    "    ctx.lineTo(ex - 12 * Math.cos(hd + 0.4), ey - 12 * Math.sin(hd + 0.4)); ctx.fill();\n",
    "    if (tg.heading > 0) {\n",
    "      ctx.setLineDash([6, 5]); ctx.lineWidth = 1.5; ctx.beginPath();\n",
    "      for (var s = -1; s <= 1; s += 2) {\n",
    "        ctx.moveTo(x, y);\n",
    "        ctx.lineTo(px(tg.x + a * Math.cos(tg.phi + s * tg.heading)), py(tg.y + a * Math.sin(tg.phi + s * tg.heading)));\n",
    "      }\n",
    "      ctx.stroke(); ctx.setLineDash([]);\n",
    "    }\n",
    "  }\n",
    "  function draw() {\n",
    "    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);\n",
    "    ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, view.w, view.h);\n",
    "    var g = grid();\n",
    "    frame = stateAt(t, state);\n",
    "    ctx.lineCap = 'round'; ctx.lineJoin = 'round';\n",
    "    if (trailBox.checked) {\n",
    "      ctx.strokeStyle = C.trail; ctx.lineWidth = 2; ctx.beginPath();\n",
    "      ctx.moveTo(px(F[0]), py(F[1]));\n",
    "      for (var k = 1; k <= frame; k++) ctx.lineTo(px(F[k * S]), py(F[k * S + 1]));\n",
    "      ctx.lineTo(px(state[0]), py(state[1])); ctx.stroke();\n",
    "    }\n",
    "    if (D.target) drawTarget();\n",
    "    ctx.strokeStyle = C.start; ctx.lineWidth = 2;\n",
    "    ctx.strokeRect(px(F[0]) - 6, py(F[1]) - 6, 12, 12);\n",
    "    body(state, pts);\n",
    "    var mean = 0; for (var i = 0; i <= nj; i++) mean += L[i] / (nj + 1);\n",
    "    var lw = Math.min(14, Math.max(4, 0.12 * mean * view.scale));\n",
    "    ctx.strokeStyle = C.body; ctx.lineWidth = lw; ctx.beginPath();\n",
    "    ctx.moveTo(px(pts[0]), py(pts[1]));\n",
    "    for (var i = 1; i < nj + 2; i++) ctx.lineTo(px(pts[2 * i]), py(pts[2 * i + 1]));\n",
    "    ctx.stroke();\n",
    "    ctx.fillStyle = C.joint;\n",
    "    for (var i = 1; i < nj + 2; i++) {\n",
    "      ctx.beginPath(); ctx.arc(px(pts[2 * i]), py(pts[2 * i + 1]), 0.45 * lw, 0, 2 * Math.PI); ctx.fill();\n",
    "    }\n",
    "    ctx.fillStyle = C.head; ctx.beginPath();\n",
    "    ctx.arc(px(pts[0]), py(pts[1]), 0.8 * lw, 0, 2 * Math.PI); ctx.fill();\n",
    "    ctx.fillStyle = '#222'; ctx.font = '14px sans-serif';\n",
    "    ctx.fillText((D.title ? D.title + '   ' : '') + 't = ' + t.toFixed(2) + ' s   grid ' + g.toPrecision(2) + ' m', 10, 18);\n",
    "    timeLbl.textContent = 't = ' + t.toFixed(3) + ' / ' + t1.toFixed(2) + ' s';\n",
    "    slider.value = span > 0 ? Math.round(10000 * (t - t0) / span) : 0;\n",
    "    playBtn.textContent = playing ? 'Pause' : 'Play';\n",
    "    var r = canvas.getBoundingClientRect();\n",
    "    probe.textContent = JSON.stringify({ t: t, frame: frame, playing: playing, speed: speed,\n",
    "      scale: view.scale, ox: view.ox, oy: view.oy, canvas_left: r.left, canvas_top: r.top,\n",
    "      canvas_width: view.w, canvas_height: view.h, dpr: view.dpr, colours: C });\n",
    "  }\n",
    "  function tick(now) {\n",
    "    if (last !== null && playing && span > 0) {\n",
    "      t += speed * Math.min(0.25, (now - last) / 1000);\n",
    "      if (t > t1) t = t0 + (t - t1) % span;\n",
    "    }\n",
    "    last = now;\n",
    "    draw();\n",
    "    window.requestAnimationFrame(tick);\n",
    "  }\n",
    "  playBtn.addEventListener('click', function () { playing = !playing; draw(); });\n",
    "  slider.addEventListener('input', function () { t = t0 + span * slider.value / 10000; draw(); });\n",
    "  speedSel.addEventListener('change', function () { speed = parseFloat(speedSel.value); draw(); });\n",
    "  trailBox.addEventListener('change', draw);\n",
    "  window.addEventListener('resize', function () { layout(); draw(); });\n",
    "  document.addEventListener('keydown', function (e) {\n",
    "    if (e.key === ' ') { playing = !playing; e.preventDefault(); draw(); }\n",
    "  });\n",
    "  for (var i = 0; i < speedSel.options.length; i++)\n",
    "    if (parseFloat(speedSel.options[i].value) === speed) speedSel.selectedIndex = i;\n",
    "  layout();\n",
    "  draw();\n",
    "  window.requestAnimationFrame(tick);\n",
    "})();\n",
    "</script>\n</body>\n</html>\n",
    NULL};

static void put_lines(FILE *f, const char *const *lines) {
  for (; *lines; lines++) fputs(*lines, f);
}

/* text for HTML element content */
static void put_html(FILE *f, const char *s) {
  for (; *s; s++) {
    if (*s == '<') fputs("&lt;", f);
    else if (*s == '>') fputs("&gt;", f);
    else if (*s == '&') fputs("&amp;", f);
    else fputc(*s, f);
  }
}

/* text as a JSON string that is also safe inside <script> */
static void put_json_string(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
    else if (c < 0x20 || c == '<' || c == '>' || c == '&') fprintf(f, "\\u%04x", c);
    else fputc(c, f);
  }
  fputc('"', f);
}

int rr_animate_write(FILE *f, const rr_Trajectory *tr, const double *length,
                     const rr_FigureTarget *target, const char *title) {
  const char *name = title ? title : tr->source ? tr->source : "";
  put_lines(f, page_head);
  put_html(f, name[0] ? name : "rootless animation");
  put_lines(f, page_style);

  /* the data: t, and per frame x, y, phi, q1..q{nj} */
  fprintf(f, "var DATA = {\"title\": ");
  put_json_string(f, name);
  fprintf(f, ", \"nj\": %d,\n\"length\": [", tr->nj);
  for (int i = 0; i <= tr->nj; i++) fprintf(f, "%s%.10g", i ? ", " : "", length[i]);
  fputs("],\n\"target\": ", f);
  if (target && target->set && isnan(target->pose[2]))
    fprintf(f, "{\"x\": %.10g, \"y\": %.10g, \"phi\": null, \"position\": %.10g, \"heading\": 0}",
            target->pose[0], target->pose[1], target->position_tol);
  else if (target && target->set)
    fprintf(f, "{\"x\": %.10g, \"y\": %.10g, \"phi\": %.10g, \"position\": %.10g, \"heading\": %.10g}",
            target->pose[0], target->pose[1], target->pose[2], target->position_tol,
            target->heading_tol);
  else
    fputs("null", f);
  int cols[3] = {rr_trajectory_col(tr, "x"), rr_trajectory_col(tr, "y"), rr_trajectory_col(tr, "phi")};
  int q1 = rr_trajectory_col(tr, "q1");
  fputs(",\n\"t\": [", f);
  for (long r = 0; r < tr->nrows; r++)
    fprintf(f, "%s%.10g", r ? (r % 16 ? "," : ",\n") : "", tr->v[(size_t)r * (size_t)tr->ncols]);
  fputs("],\n\"frames\": [\n", f);
  for (long r = 0; r < tr->nrows; r++) {
    const double *row = tr->v + (size_t)r * (size_t)tr->ncols;
    fprintf(f, "%s%.10g,%.10g,%.9g", r ? ",\n" : "", row[cols[0]], row[cols[1]], row[cols[2]]);
    for (int j = 0; j < tr->nj; j++) fprintf(f, ",%.9g", row[q1 + j]);
  }
  fputs("]};\n", f);
  put_lines(f, page_script);
  return ferror(f) ? -1 : 0;
}
