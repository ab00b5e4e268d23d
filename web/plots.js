// Time plots on uPlot (canvas, built for long time series): the mode intervals shaded behind the
// lines, zoom by dragging (double-click resets), and an optional log scale.
import uPlot from './vendor/uPlot.esm.js';

export const MODE_COLORS = { sun: 'rgba(255, 196, 0, 0.16)', nadir: 'rgba(0, 140, 255, 0.12)', gmo: 'rgba(170, 0, 255, 0.12)' };
const LINE_COLORS = ['#d62728', '#1f77b4', '#2ca02c', '#ff7f0e'];
// The smallest value a log axis draws: exact zeros (a slip that explains everything) sit on it.
export const LOG_FLOOR = 1e-17;

// A number as C's printf("%.{p}g") prints it: the page's numbers read as the command line's.
export function fmtG(x, p = 3) {
  if (x === null || x === undefined) return 'none';
  if (!Number.isFinite(x)) return Number.isNaN(x) ? 'nan' : x > 0 ? 'inf' : '-inf';
  if (x === 0) return '0';
  const e = Math.floor(Math.log10(Math.abs(Number(x.toPrecision(p)))));
  if (e < -4 || e >= p) {
    let [m, ex] = x.toExponential(p - 1).split('e');
    if (m.includes('.')) m = m.replace(/0+$/, '').replace(/\.$/, '');
    const n = Number(ex);
    return m + 'e' + (n < 0 ? '-' : '+') + String(Math.abs(n)).padStart(2, '0');
  }
  let s = x.toFixed(Math.max(0, p - 1 - e));
  if (s.includes('.')) s = s.replace(/0+$/, '').replace(/\.$/, '');
  return s;
}

function shade(intervals) {
  return (u) => {
    const { ctx } = u;
    const { top, height } = u.bbox;
    ctx.save();
    for (const iv of intervals) {
      const x0 = u.valToPos(iv.t0, 'x', true), x1 = u.valToPos(iv.t1, 'x', true);
      const left = Math.max(x0, u.bbox.left), right = Math.min(x1, u.bbox.left + u.bbox.width);
      if (right <= left) continue;
      ctx.fillStyle = MODE_COLORS[iv.mode] || 'rgba(0,0,0,0.05)';
      ctx.fillRect(left, top, right - left, height);
    }
    ctx.restore();
  };
}

/// el: the plot's container; t: times; lines: [{label, values}]; intervals: [{t0, t1, mode}].
export function timePlot(el, { title, t, lines, intervals = [], log = false, yLabel = '' }) {
  el.replaceChildren();
  const data = [Float64Array.from(t)];
  for (const l of lines) {
    data.push(log ? l.values.map((v) => (v > LOG_FLOOR ? v : LOG_FLOOR)) : l.values);
  }
  const width = Math.max(320, Math.min(el.clientWidth || 900, 1100));
  const opts = {
    title, width, height: 300,
    scales: { x: { time: false }, y: log ? { distr: 3 } : {} },
    // a log axis labels its decades only (uPlot ticks every 1..9 of each)
    axes: [{ label: 't [s]' }, { label: yLabel, size: 70,
      values: (u, vals) => vals.map((v) => (!log || Math.abs(Math.log10(v) - Math.round(Math.log10(v))) < 1e-9 ? fmtG(v, 3) : '')) }],
    series: [{ label: 't [s]', value: (u, v) => (v == null ? '' : fmtG(v, 6)) },
      ...lines.map((l, i) => ({ label: l.label, stroke: LINE_COLORS[i % LINE_COLORS.length], width: 1.5,
        value: (u, v) => (v == null ? '' : fmtG(v, 4)) }))],
    cursor: { drag: { x: true, y: false } },
    hooks: { drawClear: [shade(intervals)] },
    legend: { live: true },
  };
  return new uPlot(opts, data, el);
}
