#include "compare_report.hpp"

#include "commands.hpp"

#include <algorithm>
#include <cstdlib>

namespace nprt::app {

std::string debugPixelCommand(const std::vector<std::string>& args, bool gl) {
  std::string cmd = "nprt";
  bool inCompare = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (!inCompare && a == "compare") {
      inCompare = true;
      cmd += " render";
      continue;
    }
    if (inCompare) {
      if (a == "--fail-unexplained") continue; // a flag: no value follows
      bool dropped = false;
      for (const char* o : {"--out", "--backends", "--fail-coverage", "--fail-within1"}) {
        const std::string opt = o;
        if (a == opt) { // the option and its value
          ++i;
          dropped = true;
        } else if (a.rfind(opt + "=", 0) == 0) {
          dropped = true;
        }
      }
      if (dropped) continue;
    }
    cmd += " " + shellQuoted(a);
  }
  return cmd + " --debug-pixel {X},{Y}" + (gl ? " --backend gl" : "") + " --out pixel.png";
}

namespace {

// The page: report.json's content as R, the panels and the table built from it. Images are
// referenced beside the page (cpu.png, gl.png, diff.png, overlay.png), never drawn into a canvas,
// so that a page opened from the file system works in every browser.
const char* kPage = R"html(<!doctype html>
<html><head><meta charset="utf-8"><title>nprt compare: cpu vs @@B@@</title>
<style>
body{font-family:sans-serif;margin:16px;color:#222;background:#fafafa}
h1{font-size:20px;margin:0 0 6px} h2{font-size:16px;margin:18px 0 6px}
code{background:#eee;padding:1px 4px;font-size:12px}
p{margin:4px 0}
.panels{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start;margin-top:8px}
.panel{margin:0;border:1px solid #999;background:#fff}
.panel figcaption{font-weight:bold;font-size:13px;padding:4px 6px;background:#e4e4e4;border-bottom:1px solid #999;
  white-space:nowrap;overflow:hidden;text-overflow:ellipsis}
.view{position:relative;overflow:hidden;cursor:grab;background:#fff}
.view img{position:absolute;left:0;top:0;transform-origin:0 0;image-rendering:pixelated;user-select:none;
  -webkit-user-drag:none;pointer-events:none}
.mark{position:absolute;box-sizing:border-box;border:2px solid #00d000;pointer-events:none;display:none}
.ring{position:absolute;box-sizing:border-box;border:2px solid #f1001e;border-radius:50%;pointer-events:none}
table{border-collapse:collapse;font-size:13px;background:#fff}
td,th{padding:2px 6px;border-bottom:1px solid #ddd;text-align:left;vertical-align:middle}
tr.row{cursor:pointer} tr.row:hover{background:#ffffe0} tr.sel{background:#fff3b0}
.sw{display:inline-block;width:12px;height:12px;border:1px solid #888;vertical-align:middle;margin-right:4px}
.crop{position:relative;display:inline-block;width:72px;height:72px;background-repeat:no-repeat;
  image-rendering:pixelated;border:1px solid #888;margin-right:4px;vertical-align:middle}
.crop i{position:absolute;left:31px;top:31px;width:10px;height:10px;box-sizing:border-box;border:1px solid #00d000}
.keys{color:#555;font-size:12px}
</style></head><body>
<h1>nprt compare: cpu vs @@B@@</h1>
<p><code id="command"></code></p>
<p id="headline"></p>
<p class="keys">Every panel shows the same place, three side by side at a size that fits the window: wheel or
+ / - to zoom (up to 64x, about the cursor), 1 for full size (one image pixel a screen pixel), 0 for the whole
image, drag to pan, F to flip the flip panel (it shows @@B@@ while the mouse is over it), N / P for the next /
previous mismatch; a row of the table zooms to its pixel. The address keeps the pixel (#pixel=X,Y).</p>
<div class="panels" id="panels"></div>
<h2>Mismatched pixels</h2>
<p id="listed"></p>
<table id="mismatches"><thead><tr><th>#</th><th>pixel</th><th>class</th><th>cpu</th><th>@@B@@</th>
<th>cpu primitive</th><th>@@B@@ primitive</th><th>cpu, @@B@@ (8x)</th><th>explain it</th></tr></thead><tbody></tbody></table>
<h2>Classes</h2>
<table id="classes"></table>
<h2>Figures</h2>
<table id="figures"></table>
<h2>What made it</h2>
<table id="made"></table>
<pre id="state" style="display:none"></pre>
<script>
const R = @@DATA@@, B = "@@B@@", CMD = @@CMD@@;
const W = R.width, H = R.height;
// The panels' size: three across the window (body margins 2 x 16, gaps 2 x 12, borders 6 x 1),
// never larger than the image; the whole image at zoom FIT, full size at zoom 1.
const FIT = Math.min(1, (innerWidth - 32 - 24 - 6) / (3 * W));
const VW = Math.max(1, Math.floor(W * FIT)), VH = Math.max(1, Math.floor(H * FIT));
const S = {zoom: FIT, cx: W / 2, cy: H / 2, flip: false, hover: false, pixel: null, selected: -1};
const CLASSES = {
  "edge": "centre at an edge: the pixel centre lies within one snapping step (1/256 px; Embree 1e-3 px) of an " +
    "edge of either triangle, where float snapping may fall either way",
  "depth-tie": "depth tie: both triangles cover the centre at depths within the backend's float depth error, " +
    "where the depth test may fall either way",
  "line": "line pixel: a feature line covers the pixel (in a CPU render of the lines alone); the line's " +
    "parallelogram against the mesh pushed back by polygon offset decides it, not a triangle's edge or depth",
  "unexplained": "none of the above: a defect until its trace (the row's command) explains it"};
const el = (tag, attrs, text) => {
  const e = document.createElement(tag);
  for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
  if (text !== undefined) e.textContent = text;
  return e;
};
const pct = (x) => (100 * x).toFixed(4) + "%";
const rgba = (c) => "rgba(" + c[0] + "," + c[1] + "," + c[2] + "," + (c[3] / 255).toFixed(3) + ")";

document.getElementById("command").textContent = R.command;
document.getElementById("headline").textContent = W + "x" + H + ", style " + R.scene.style + ": " +
  pct(R.identical_share) + " identical, " + pct(R.within1_share) + " within 1; " + R.mismatch_pixels +
  " pixels differ in primitive (" + R.mismatch_at_edge + " at an edge, " + R.mismatch_depth_tie +
  " depth ties, " + R.mismatch_line + " line pixels, " + R.mismatch_unexplained + " unexplained)" +
  ("unit_pixels" in R ? "; " + R.unit_pixels + " one unit apart (" + R.unit_texture_filter +
   " llvmpipe's fixed-point texture filter; of " + R.unit_traced + " traced, " + R.unit_rounding_tie +
   " rounding ties, " + R.unit_unexplained + " unexplained)." : ".");

const PANELS = [
  {name: "cpu", label: "cpu: nprt's rasterizer (" + R.cpu_model + ", " + R.threads +
   (R.threads === 1 ? " thread)" : " threads)"), src: "cpu.png"},
  {name: B, label: B === "gl" ? "gl: " + R.gl_renderer + ", " + R.gl_version : "embree: ray casts", src: B + ".png"},
  {name: "flip", label: "", src: "cpu.png"},
  {name: "overlay", label: "mismatches in red, ringed (orange: 1 unit) over the faded cpu image", src: "overlay.png"},
  {name: "diff", label: "difference: black equal, blue 1 .. red 8+, magenta one backend only; mismatches ringed", src: "diff.png"}];
const views = [];
for (const p of PANELS) {
  const fig = el("figure", {class: "panel", "data-name": p.name});
  const cap = el("figcaption", {title: p.label}, p.label);
  const view = el("div", {class: "view"});
  view.style.width = VW + "px", view.style.height = VH + "px";
  fig.style.width = VW + "px"; // a long caption is cut (whole on hover) rather than widening its panel
  const img = el("img", {src: p.src, width: W, height: H, alt: p.name});
  const mark = el("div", {class: "mark"});
  view.append(img, mark), fig.append(cap, view);
  document.getElementById("panels").append(fig);
  views.push({p, fig, cap, view, img, mark});
  if (p.name === "flip") {
    view.addEventListener("mouseenter", () => { S.hover = true; apply(); });
    view.addEventListener("mouseleave", () => { S.hover = false; apply(); });
  }
  view.addEventListener("wheel", (e) => {
    e.preventDefault();
    const r = view.getBoundingClientRect();
    zoomAbout(e.deltaY < 0 ? 2 : 0.5, e.clientX - r.left, e.clientY - r.top);
  }, {passive: false});
  view.addEventListener("mousedown", (e) => {
    let x = e.clientX, y = e.clientY;
    const move = (m) => { S.cx -= (m.clientX - x) / S.zoom; S.cy -= (m.clientY - y) / S.zoom; x = m.clientX; y = m.clientY; apply(); };
    const up = () => { removeEventListener("mousemove", move); removeEventListener("mouseup", up); };
    addEventListener("mousemove", move), addEventListener("mouseup", up);
  });
}

// The image point under (vx, vy) of a view stays there.
function zoomAbout(f, vx, vy) {
  const z = Math.min(64, Math.max(FIT, S.zoom * f));
  const ix = S.cx + (vx - VW / 2) / S.zoom, iy = S.cy + (vy - VH / 2) / S.zoom;
  S.cx = ix - (vx - VW / 2) / z, S.cy = iy - (vy - VH / 2) / z, S.zoom = z;
  apply();
}

function apply() {
  const z = S.zoom, tx = VW / 2 - S.cx * z, ty = VH / 2 - S.cy * z;
  const flipped = S.flip || S.hover;
  for (const v of views) {
    v.img.style.transform = "translate(" + tx + "px," + ty + "px) scale(" + z + ")";
    if (v.p.name === "flip") {
      const src = flipped ? B + ".png" : "cpu.png";
      if (v.img.getAttribute("src") !== src) v.img.setAttribute("src", src);
      v.cap.textContent = v.cap.title = "flip: showing " + (flipped ? B : "cpu") + " (hover or F for " + (flipped ? "cpu" : B) + ")";
    }
    for (const r of v.rings || []) { // the overlay's rings: a mismatch is findable at any zoom
      const s = Math.max(14, 3 * z);
      r.el.style.left = (tx + (r.x + 0.5) * z - s / 2) + "px";
      r.el.style.top = (ty + (r.y + 0.5) * z - s / 2) + "px";
      r.el.style.width = r.el.style.height = s + "px";
    }
    if (S.pixel) {
      const s = Math.max(z, 10);
      v.mark.style.display = "block";
      v.mark.style.left = (tx + (S.pixel[0] + 0.5) * z - s / 2) + "px";
      v.mark.style.top = (ty + (S.pixel[1] + 0.5) * z - s / 2) + "px";
      v.mark.style.width = v.mark.style.height = s + "px";
    }
  }
  // The page's state, for tests and for anyone who reads the DOM: zoom, centre and each panel's place.
  document.getElementById("state").textContent = JSON.stringify({
    zoom: S.zoom, fit: FIT, cx: S.cx, cy: S.cy, flip: flipped, pixel: S.pixel, selected: S.selected, hash: location.hash,
    panels: views.map((v) => {
      const r = v.view.getBoundingClientRect();
      return {name: v.p.name, label: v.cap.textContent, x: r.left, y: r.top, width: r.width, height: r.height};
    })});
}

function showPixel(x, y, zoom) {
  S.pixel = [x, y], S.cx = x + 0.5, S.cy = y + 0.5, S.zoom = zoom || 16;
  history.replaceState(null, "", "#pixel=" + x + "," + y + (S.flip ? "&flip=" + B : ""));
  apply();
}

// The mismatch table: at most 1000 rows (report.json lists up to 10,000), each ringed in the
// overlay and the difference.
const M = R.mismatches, shown = Math.min(M.length, 1000);
for (const v of views)
  if (v.p.name === "overlay" || v.p.name === "diff") {
    v.rings = M.slice(0, shown).map((m) => ({x: m.x, y: m.y, el: el("div", {class: "ring"})}));
    v.view.append(...v.rings.map((r) => r.el));
  }
document.getElementById("listed").textContent = M.length === 0 ? "None: every pixel has the same primitive in both." :
  "Showing " + shown + " of " + R.mismatch_pixels + " (report.json lists " + R.mismatches_listed + "). Image " +
  "coordinates, origin top left, as --debug-pixel takes them.";
const rows = [];
const crop = (src, x, y) => {
  const c = el("span", {class: "crop", title: src + " around (" + x + ", " + y + ")"});
  c.style.backgroundImage = "url(" + src + ")";
  c.style.backgroundSize = W * 8 + "px " + H * 8 + "px";
  c.style.backgroundPosition = -(x - 4) * 8 + "px " + -(y - 4) * 8 + "px";
  c.append(el("i"));
  return c;
};
const swatch = (c) => {
  const td = el("td");
  const s = el("span", {class: "sw"});
  s.style.background = rgba(c);
  td.append(s, document.createTextNode(c.join(", ")));
  return td;
};
for (let k = 0; k < shown; ++k) {
  const m = M[k];
  const tr = el("tr", {class: "row", "data-x": m.x, "data-y": m.y});
  const crops = el("td");
  crops.append(crop("cpu.png", m.x, m.y), crop(B + ".png", m.x, m.y));
  const cmd = el("td");
  cmd.append(el("code", {}, CMD.replace("{X}", m.x).replace("{Y}", m.y)));
  tr.append(el("td", {}, k + 1), el("td", {}, m.x + ", " + m.y), el("td", {title: CLASSES[m.class]}, m.class),
            swatch(m.cpu), swatch(m[B]), el("td", {}, m.cpu_primitive === null ? "none" : m.cpu_primitive),
            el("td", {}, m[B + "_primitive"] === null ? "none" : m[B + "_primitive"]), crops, cmd);
  tr.addEventListener("click", () => select(k, true));
  document.querySelector("#mismatches tbody").append(tr);
  rows.push(tr);
}
function select(k, scroll) {
  if (S.selected >= 0) rows[S.selected].classList.remove("sel");
  S.selected = k;
  rows[k].classList.add("sel");
  const top = document.getElementById("panels").getBoundingClientRect().top;
  if (scroll && (top < 0 || top > innerHeight / 2)) document.getElementById("panels").scrollIntoView({block: "start"});
  showPixel(M[k].x, M[k].y, 16);
}

const classes = document.getElementById("classes");
for (const c in CLASSES) {
  const n = c === "edge" ? R.mismatch_at_edge : c === "depth-tie" ? R.mismatch_depth_tie :
            c === "line" ? R.mismatch_line : R.mismatch_unexplained;
  const tr = el("tr");
  tr.append(el("th", {}, c), el("td", {}, n), el("td", {}, CLASSES[c]));
  classes.append(tr);
}
const FIGURES = [
  ["pixels", "pixels in the image"], ["covered_cpu", "pixels the cpu covered (a primitive id set)"],
  ["covered_" + B, "pixels " + B + " covered"], ["identical_share", "share of pixels whose four channels are equal"],
  ["within1_share", "share whose every channel differs by at most 1"], ["within2_pixels", "pixels within 2"],
  ["max_channel_diff", "the largest channel difference"], ["psnr_db", "PSNR over RGB"],
  ["mismatch_pixels", "pixels whose primitive differs: coverage_mismatch + primid_mismatch, and the four classes' sum"],
  ["coverage_mismatch", "covered by one backend only"], ["primid_mismatch", "covered by both, by different primitives"],
  ["primid_agreement", "share of covered_cpu whose primitive agrees"],
  ["depth_mismatch", "gl: same primitive, D24 depths more than 2 steps apart. llvmpipe evaluates each pixel's " +
   "depth from float plane equations, nprt from double ones rounded once (raster/setup.hpp), so the two part by " +
   "up to depth_max_steps; no colour reads the depth, and the depth test between two primitives this close is " +
   "what mismatch_depth_tie explains"],
  ["depth_max_steps", "gl: the largest D24 difference where both show the same primitive"],
  ["unit_pixels", "gl: same primitive, colours one unit apart in some channel"],
  ["unit_texture_filter", "of unit_pixels, in a style that samples a texture, with llvmpipe on its default " +
   "8.8 fixed-point filter for RGBA8 textures (GL-RULES.md; GALLIVM_PERF=no_aos_sampling filters in float, as nprt does)"],
  ["unit_traced", "of the others, those traced through nprt's pipeline (at most 32, evenly spread)"],
  ["unit_rounding_tie", "of unit_traced: a differing channel's float value within 0.01 of a unit of k + 1/2, where " +
   "one float ulp of the shader's arithmetic (which llvmpipe's compiler orders and fuses its own way) decides " +
   "the rounding"],
  ["unit_unexplained", "of unit_traced: the rest"]];
const figures = document.getElementById("figures");
for (const [k, what] of FIGURES) {
  if (!(k in R)) continue;
  const v = R[k], tr = el("tr");
  tr.append(el("th", {}, k), el("td", {}, typeof v === "number" && k.endsWith("_share") || k === "primid_agreement" ?
            v + " (" + pct(v) + ")" : String(v)), el("td", {}, what));
  figures.append(tr);
}
const made = document.getElementById("made");
const facts = Object.assign({}, R.scene);
for (const k of ["gl_renderer", "gl_version", "gl_platform", "cpu_model", "threads", "LP_NUM_THREADS", "GALLIVM_PERF",
                 "LP_PERF"])
  if (k in R) facts[k] = R[k];
for (const k in facts) {
  const tr = el("tr");
  tr.append(el("th", {}, k), el("td", {}, String(facts[k])));
  made.append(tr);
}

addEventListener("keydown", (e) => {
  if (e.key === "f" || e.key === "F") S.flip = !S.flip;
  else if (e.key === "+" || e.key === "=") return zoomAbout(2, VW / 2, VH / 2);
  else if (e.key === "-") return zoomAbout(0.5, VW / 2, VH / 2);
  else if (e.key === "0") S.zoom = FIT, S.cx = W / 2, S.cy = H / 2;
  else if (e.key === "1") S.zoom = 1;
  else if ((e.key === "n" || e.key === "p") && rows.length)
    return select((S.selected + (e.key === "n" ? 1 : rows.length - 1)) % rows.length, false);
  else return;
  apply();
});

// The address: #pixel=X,Y zooms there, flip=B flips, click=K clicks row K (as a user would).
const hash = new URLSearchParams(location.hash.slice(1));
if (hash.get("flip") === B) S.flip = true;
if (hash.has("pixel")) {
  const [x, y] = hash.get("pixel").split(",").map(Number);
  if (Number.isInteger(x) && Number.isInteger(y)) showPixel(x, y, Number(hash.get("zoom")) || 16);
}
if (hash.has("click") && rows[Number(hash.get("click"))]) rows[Number(hash.get("click"))].click();
apply();
</script></body></html>
)html";

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
}

/// JSON as a JavaScript literal inside a <script>: "</" would end the script.
std::string scriptJson(const nlohmann::ordered_json& j) {
  std::string s = j.dump();
  replaceAll(s, "</", "<\\/");
  return s;
}

} // namespace

std::string compareHtml(const nlohmann::ordered_json& report, const std::string& nameB,
                        const std::string& debugCommand) {
  std::string page = kPage;
  replaceAll(page, "@@B@@", nameB); // the page's own markers first: the data may hold anything
  replaceAll(page, "@@CMD@@", scriptJson(debugCommand));
  replaceAll(page, "@@DATA@@", scriptJson(report));
  return page;
}

} // namespace nprt::app
