// The page's time charts, the one module that knows they are uPlot (bundled offline by
// `cargo xtask js`; the page imports it from crates/web/src/charts.rs). It exports
// `createChart(host, spec)`, which returns a handle the page drives, and
// `exportPng(handles, background)`, the charts stacked in one PNG (a data URL).
//
// The bridge from the wasm side is one call per chart and refresh: `handle.setData(buf, rows,
// gaps)`, where `buf` is a Float64Array of columns laid end to end (time in s, then one column
// per series, `rows` values each) that the page copies in with one memcpy and reuses. The
// columns handed to uPlot are views of it (no copy), unless `gaps` says a column holds a
// non-finite value, which uPlot must see as null (a gap).
//
// Reading and zooming: the legend shows each series' newest value, and the value under the
// cursor while hovering (the cursors of all charts move together, so a time reads across
// them); dragging across a chart zooms its time axis, and it stays zoomed while new data
// arrives; a double click goes back to the live window. `host.dataset.readout` says which the
// legend shows ("live" or "hover"), `host.dataset.zoomed` whether the chart is zoomed and
// `host.dataset.window` the time window shown ("min|max", s).
//
// uPlot's stylesheet is bundled beside this file (charts.css) and linked once, from this
// origin, as the page's Content-Security-Policy wants (style-src 'self').

import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";

const SYNC_KEY = "idlab-charts";
const AXIS = "#9aa1ab";
const GRID = "#2a2e35";
const HEIGHT_PX = 170;

let stylesheet = null;

function linkStylesheet() {
  if (stylesheet) return;
  stylesheet = document.createElement("link");
  stylesheet.rel = "stylesheet";
  stylesheet.href = new URL("charts.css", import.meta.url).href;
  document.head.appendChild(stylesheet);
}

// A value as the legend shows it: 4 significant figures, no exponent for the lab's ranges.
export function formatValue(v) {
  if (v == null || !Number.isFinite(v)) return "--";
  const a = Math.abs(v);
  if (a >= 1000) return v.toFixed(0);
  if (a >= 100) return v.toFixed(1);
  if (a >= 10) return v.toFixed(2);
  return v.toFixed(3);
}

function axis(label) {
  return {
    label,
    stroke: AXIS,
    grid: { stroke: GRID, width: 1 },
    ticks: { stroke: GRID, width: 1 },
    labelSize: 18,
    font: "11px system-ui, sans-serif",
    labelFont: "11px system-ui, sans-serif",
  };
}

// The columns of `buf` as uPlot's data: views, or arrays with nulls where a value is not finite.
function columns(buf, rows, cols, gaps) {
  const data = new Array(cols);
  for (let k = 0; k < cols; k++) {
    const view = buf.subarray(k * rows, (k + 1) * rows);
    data[k] = gaps ? Array.from(view, (v) => (Number.isFinite(v) ? v : null)) : view;
  }
  return data;
}

// spec: { title, unit, series: [{ label, color, dash }] }.
export function createChart(host, spec) {
  linkStylesheet();
  const cols = spec.series.length + 1;
  let rows = 0;
  let zoomed = false;
  const width = () => Math.max(host.clientWidth, 200);
  const opts = {
    title: spec.title,
    width: width(),
    height: HEIGHT_PX,
    scales: { x: { time: false } },
    // The cursors move together; each chart zooms on its own (drags and double clicks are not
    // passed on).
    cursor: {
      sync: { key: SYNC_KEY, filters: { pub: (type) => !/^(mousedown|mouseup|dblclick)$/.test(type) } },
      drag: { x: true, y: false, setScale: true },
    },
    legend: { live: true },
    axes: [axis("t (s)"), axis(spec.unit)],
    series: [
      { label: "t (s)", value: (u, v) => formatValue(v) },
      ...spec.series.map((s) => ({
        label: s.label,
        stroke: s.color,
        width: s.dash ? 1 : 1.5,
        dash: s.dash ? [5, 4] : undefined,
        value: (u, v) => formatValue(v),
      })),
    ],
    hooks: {
      // A drag's selection, just before uPlot zooms to it.
      setSelect: [
        (u) => {
          if (u.select.width > 0) {
            zoomed = true;
            host.dataset.zoomed = "true";
          }
        },
      ],
      // The time window shown, for tests and instructors' scripts: "min|max" in s.
      setScale: [
        (u, key) => {
          if (key === "x") host.dataset.window = `${u.scales.x.min}|${u.scales.x.max}`;
        },
      ],
      setCursor: [(u) => showLatestUnlessHovering(u)],
      setLegend: [
        (u) => {
          const hovering = u.cursor.left != null && u.cursor.left >= 0;
          host.dataset.readout = hovering ? "hover" : "live";
        },
      ],
    },
  };
  const empty = Array.from({ length: cols }, () => new Float64Array(0));
  const plot = new uPlot(opts, empty, host);
  host.dataset.readout = "live";
  host.dataset.zoomed = "false";

  function showLatestUnlessHovering(u) {
    const hovering = u.cursor.left != null && u.cursor.left >= 0;
    if (!hovering && rows > 0 && u.legend.idx !== rows - 1) u.setLegend({ idx: rows - 1 });
  }

  // New data: the live window follows it, a zoomed one stays where it is.
  function setData(buf, n, gaps) {
    rows = n;
    plot.setData(columns(buf, n, cols, gaps), !zoomed);
    showLatestUnlessHovering(plot);
  }

  // After uPlot's own double click (back to the whole window): follow the data again.
  function unzoom() {
    zoomed = false;
    host.dataset.zoomed = "false";
    plot.setData(plot.data, true);
    showLatestUnlessHovering(plot);
  }
  plot.over.addEventListener("dblclick", unzoom);

  const resize = new ResizeObserver(() => {
    const w = width();
    if (w !== plot.width) plot.setSize({ width: w, height: HEIGHT_PX });
  });
  resize.observe(host);

  return {
    setData,
    unzoom,
    title: spec.title,
    // For the PNG: the plot's canvas, and its legend as (label, value, colour) rows.
    canvas: () => plot.ctx.canvas,
    legendRows: () =>
      plot.series.map((s, i) => ({
        label: s.label,
        value: formatValue(plot.legend.idx == null ? null : plot.data[i][plot.legend.idx]),
        color: i === 0 ? AXIS : s.stroke(plot, i),
      })),
    destroy() {
      resize.disconnect();
      plot.over.removeEventListener("dblclick", unzoom);
      plot.destroy();
    },
  };
}

// Every chart in one PNG: for each, its title and legend (the values shown), then its plot.
export function exportPng(handles, background) {
  const dpr = window.devicePixelRatio || 1;
  const line = Math.round(16 * dpr);
  const parts = handles.map((h) => ({ h, canvas: h.canvas(), rows: h.legendRows() }));
  const width = Math.max(1, ...parts.map((p) => p.canvas.width));
  const height = parts.reduce((sum, p) => sum + 2 * line + p.canvas.height, 0);
  const sheet = document.createElement("canvas");
  sheet.width = width;
  sheet.height = Math.max(1, height);
  const ctx = sheet.getContext("2d");
  ctx.fillStyle = background;
  ctx.fillRect(0, 0, sheet.width, sheet.height);
  ctx.font = `${Math.round(12 * dpr)}px system-ui, sans-serif`;
  ctx.textBaseline = "middle";
  let y = 0;
  for (const { h, canvas, rows } of parts) {
    ctx.fillStyle = "#e8e8e8";
    ctx.fillText(h.title, 4 * dpr, y + line / 2);
    let x = 4 * dpr;
    for (const r of rows) {
      const text = `${r.label} ${r.value}`;
      ctx.fillStyle = r.color;
      ctx.fillText(text, x, y + line * 1.5);
      x += ctx.measureText(text).width + 12 * dpr;
    }
    y += 2 * line;
    ctx.drawImage(canvas, 0, y);
    y += canvas.height;
  }
  return sheet.toDataURL("image/png");
}
