// HTML replay: data as compact JavaScript literals plus a small canvas player.
#include "rfidslam/explore/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

namespace rfidslam::explore {
namespace {

constexpr std::string_view kBase64 =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::vector<std::uint8_t>& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i];
    const std::uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0u;
    const std::uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0u;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += kBase64[(v >> 18) & 63u];
    out += kBase64[(v >> 12) & 63u];
    out += i + 1 < bytes.size() ? kBase64[(v >> 6) & 63u] : '=';
    out += i + 2 < bytes.size() ? kBase64[v & 63u] : '=';
  }
  return out;
}

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

/// Per cell: first-seen second (uint16, 65535 = never) then the final team map state
/// (0 unknown, 1 free, 2 occupied), row-major from the bottom row.
std::string cells_base64(const ExplorationResult& r) {
  std::vector<std::uint8_t> bytes;
  const auto& seen = r.first_seen_s.data();
  bytes.reserve(seen.size() * 3);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const double t = seen[i];
    const auto s = std::isfinite(t) ? static_cast<std::uint16_t>(std::min(t, 65534.0)) : 65535;
    bytes.push_back(static_cast<std::uint8_t>(s >> 8));
    bytes.push_back(static_cast<std::uint8_t>(s & 0xFFu));
    const std::int8_t m = r.team_map.data()[i];
    bytes.push_back(m < 0 ? 0 : (m >= 50 ? 2 : 1));
  }
  return base64(bytes);
}

std::string paths_js(const ExplorationResult& r) {
  std::string js = "[";
  for (const RobotTrack& track : r.robots) {
    js += "[";
    for (std::size_t i = 0; i < track.path.size(); i += 2) {
      const StampedPose& p = track.path[i];
      js += number(p.t_s) + "," + number(p.pose.x()) + "," + number(p.pose.y()) + ",";
    }
    js += "],";
  }
  return js + "]";
}

std::string tags_js(const ExplorationResult& r) {
  std::string js = "[";
  for (const DroppedTag& t : r.tags) {
    js += "[" + number(t.t_s) + "," + number(t.position.x()) + "," + number(t.position.y()) +
          "," + std::to_string(t.dropper.value) + "],";
  }
  return js + "]";
}

std::string victims_js(const ExplorationResult& r) {
  std::string js = "[";
  for (const FoundVictim& v : r.victims_found) {
    js += "[" + number(v.t_s) + "," + number(v.position.x()) + "," + number(v.position.y()) +
          "," + std::to_string(v.robot.value) + "],";
  }
  return js + "]";
}

constexpr std::string_view kPlayer = R"JS(
const colors = ['#e6194b','#3cb44b','#4363d8','#f58231','#911eb4','#42d4f4','#f032e6','#bfef45',
  '#fabed4','#469990','#dcbeff','#9a6324','#800000','#aaffc3','#808000','#000075'];
const raw = atob(D.cells);
const n = D.w * D.h;
const seen = new Uint16Array(n), state = new Uint8Array(n);
for (let i = 0; i < n; ++i) {
  seen[i] = (raw.charCodeAt(3 * i) << 8) | raw.charCodeAt(3 * i + 1);
  state[i] = raw.charCodeAt(3 * i + 2);
}
const scale = Math.max(1, Math.floor(900 / D.w));
const canvas = document.getElementById('map');
canvas.width = D.w * scale; canvas.height = D.h * scale;
const ctx = canvas.getContext('2d');
const image = ctx.createImageData(D.w, D.h);
const px = (x) => ((x - D.ox) / D.res) * scale;
const py = (y) => (D.h - (y - D.oy) / D.res) * scale;
const slider = document.getElementById('t');
slider.max = D.end;
function draw() {
  const t = Number(slider.value);
  let explored = 0;
  for (let y = 0; y < D.h; ++y) for (let x = 0; x < D.w; ++x) {
    const i = y * D.w + x, o = 4 * ((D.h - 1 - y) * D.w + x);
    let c = [235, 235, 235];
    if (state[i] === 2) c = [90, 90, 90];
    if (seen[i] <= t) { c = [170, 215, 255]; ++explored; }
    image.data[o] = c[0]; image.data[o + 1] = c[1]; image.data[o + 2] = c[2]; image.data[o + 3] = 255;
  }
  const off = document.createElement('canvas'); off.width = D.w; off.height = D.h;
  off.getContext('2d').putImageData(image, 0, 0);
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(off, 0, 0, D.w * scale, D.h * scale);
  D.paths.forEach((p, r) => {
    ctx.strokeStyle = colors[r % colors.length]; ctx.lineWidth = 2; ctx.beginPath();
    let last = null;
    for (let k = 0; k < p.length; k += 3) {
      if (p[k] > t) break;
      if (last === null) ctx.moveTo(px(p[k + 1]), py(p[k + 2])); else ctx.lineTo(px(p[k + 1]), py(p[k + 2]));
      last = k;
    }
    ctx.stroke();
    if (last !== null) {
      ctx.fillStyle = colors[r % colors.length]; ctx.beginPath();
      ctx.arc(px(p[last + 1]), py(p[last + 2]), 5, 0, 2 * Math.PI); ctx.fill();
    }
  });
  for (const g of D.tags) if (g[0] <= t) {
    ctx.fillStyle = colors[g[3] % colors.length]; ctx.fillRect(px(g[1]) - 3, py(g[2]) - 3, 6, 6);
    ctx.strokeStyle = '#000'; ctx.lineWidth = 1; ctx.strokeRect(px(g[1]) - 3, py(g[2]) - 3, 6, 6);
  }
  let found = 0;
  for (const v of D.victims) if (v[0] <= t) {
    ++found; ctx.strokeStyle = '#d00'; ctx.lineWidth = 3; ctx.beginPath();
    ctx.moveTo(px(v[1]) - 6, py(v[2]) - 6); ctx.lineTo(px(v[1]) + 6, py(v[2]) + 6);
    ctx.moveTo(px(v[1]) + 6, py(v[2]) - 6); ctx.lineTo(px(v[1]) - 6, py(v[2]) + 6); ctx.stroke();
  }
  const tags = D.tags.filter((g) => g[0] <= t).length;
  document.getElementById('status').textContent =
    `t = ${t.toFixed(1)} s   explored ${(explored * D.res * D.res).toFixed(1)} m²   tags ${tags}   victims found ${found}/${D.victimCount}`;
}
let timer = null;
document.getElementById('play').onclick = () => {
  if (timer) { clearInterval(timer); timer = null; return; }
  timer = setInterval(() => {
    slider.value = Math.min(Number(slider.value) + D.end / 200, D.end); draw();
    if (Number(slider.value) >= D.end) { clearInterval(timer); timer = null; }
  }, 50);
};
slider.oninput = draw;
slider.value = D.end;
draw();
)JS";

}  // namespace

std::string replay_html(const ExplorationResult& result, const std::string& title) {
  const MapLimits& l = result.first_seen_s.limits();
  std::string html = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + title +
                     "</title>\n<style>body{font-family:sans-serif;margin:16px}"
                     "#t{width:900px}</style></head><body>\n<h2>" + title + "</h2>\n"
                     "<div><button id=\"play\">play / pause</button> "
                     "<input id=\"t\" type=\"range\" min=\"0\" step=\"0.5\"></div>\n"
                     "<div id=\"status\"></div>\n<canvas id=\"map\"></canvas>\n"
                     "<p>Blue: explored free area; grey: walls in the team map; lines: robot "
                     "paths; squares: tags (colour of the dropping robot); red crosses: victims "
                     "found.</p>\n<script>\nconst D = {";
  html += "w:" + std::to_string(l.width()) + ",h:" + std::to_string(l.height()) +
          ",res:" + std::to_string(l.resolution_m()) + ",ox:" + number(l.origin_m().x()) +
          ",oy:" + number(l.origin_m().y()) + ",end:" + number(result.end_s) +
          ",victimCount:" + std::to_string(result.victim_count) + ",\ncells:\"" +
          cells_base64(result) + "\",\npaths:" + paths_js(result) + ",\ntags:" +
          tags_js(result) + ",\nvictims:" + victims_js(result) + "};\n";
  html += kPlayer;
  html += "</script></body></html>\n";
  return html;
}

}  // namespace rfidslam::explore
