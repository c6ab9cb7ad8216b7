// The DOM of the replay page around the 3D view: the header, the controls
// bar, the legends, the force plot's legend and the side panel (summary,
// values at the current time, scene facts).
import { PALETTE, cssFromRgb } from './scene.js';
import { el, formatValue, statusBadge } from './ui.js';

const SPEEDS = [0.25, 0.5, 1, 2, 4, 8];
// The summary fields shown first (and emphasised), in this order; then every other field.
const KEY_FIELDS = ['status', 'time_to_goal_s', 'min_clearance_m', 'path_length_m', 'apf_active_s'];

/** Builds the page's layout and returns its live elements. */
export function buildLayout(data, runs) {
  const view3d = el('div', { class: 'view3d', tabindex: '0', 'aria-label': '3D view' });
  const hud = el('div', { class: 'hud' });
  const legend3d = el('div', { class: 'legend legend3d' });
  const help = el('div', { class: 'help', text: 'drag: orbit \u00b7 right-drag: pan \u00b7 wheel: zoom \u00b7 space: play/pause \u00b7 \u2190 \u2192: step' });
  view3d.append(hud, legend3d, help);

  const playBtn = el('button', { class: 'btn play', type: 'button', title: 'play / pause (space)' });
  const slider = el('input', { class: 'slider', type: 'range', min: '0', max: '1', step: 'any', value: '0', 'aria-label': 'time' });
  const timeText = el('span', { class: 'time-text' });
  const speedSel = el('select', { class: 'speed', title: 'playback speed', 'aria-label': 'playback speed' },
    SPEEDS.map((s) => el('option', { value: String(s), text: `${s}\u00d7`, selected: s === 1 })));
  const followBox = el('input', { type: 'checkbox', class: 'follow' });
  const cloudBox = el('input', { type: 'checkbox', class: 'show-cloud', checked: true });
  const frameBtn = el('button', { class: 'btn', type: 'button', text: 'Reset view', title: 'frame the whole scene' });
  const controls = el('div', { class: 'controls' }, [
    playBtn, slider, timeText, speedSel,
    el('label', { class: 'toggle', title: 'keep the camera on the (first) vehicle' }, [followBox, 'Follow vehicle']),
    el('label', { class: 'toggle', title: 'show the LiDAR scan' }, [cloudBox, 'LiDAR scan']),
    frameBtn,
  ]);

  const plotLegend = el('div', { class: 'legend plot-legend' });
  const plotArea = el('div', { class: 'plot-area' });
  const plot = el('div', { class: 'plot' }, [plotLegend, plotArea]);

  const panel = el('aside', { class: 'panel' });
  const header = el('header', { class: 'topbar' }, [
    el('h1', { text: data.title || 'apfsim replay' }),
    el('span', { class: 'tag', text: data.kind === 'compare' ? 'compare' : 'run' }),
    el('span', { class: 'runs-key' }, runs.map((r) => el('span', { class: 'run-key' }, [
      el('span', { class: 'swatch', style: { background: cssFromRgb(r.rgb) } }),
      r.name === r.method || !r.method ? r.name : `${r.name} (${r.method})`,
    ]))),
    el('span', { class: 'brand', text: 'apfsim view' }),
  ]);
  const stage = el('section', { class: 'stage' }, [view3d, controls, plot]);
  document.body.appendChild(el('div', { class: 'app replay' }, [header, el('main', { class: 'main' }, [stage, panel])]));
  return { view3d, hud, legend3d, playBtn, slider, timeText, speedSel, followBox, cloudBox, frameBtn, plotLegend, plotArea, panel };
}

function legendItem(swatchClass, style, text) {
  return el('span', { class: 'item' }, [el('span', { class: `sw ${swatchClass}`, style }), text]);
}

/** The 3D view's legend: each run's flown path, APF active, the plans, start and goal, the scan. */
export function fill3dLegend(box, runs, hasReplans, hasClouds) {
  const items = runs.map((r) => legendItem('sw-line', { background: cssFromRgb(r.rgb) }, `${r.name} flown`));
  items.push(legendItem('sw-halo', { background: PALETTE.apfActive }, 'APF active'));
  items.push(legendItem('sw-dash', { color: PALETTE.planned }, 'planned'));
  if (hasReplans) items.push(legendItem('sw-dot', { color: cssFromRgb(runs[0].rgb, 0.35) }, 'replans'));
  items.push(legendItem('sw-ball', { background: PALETTE.start }, 'start'));
  items.push(legendItem('sw-ball', { background: PALETTE.goal }, 'goal'));
  if (hasClouds) items.push(legendItem('sw-pts', { color: cssFromRgb(runs[0].rgb) }, 'LiDAR scan'));
  box.replaceChildren(...items);
}

/**
 * The force plot's legend: per run its curves, its APF spans and |F_t| at the
 * cursor (the returned `values` spans), then the threshold and the y-axis toggle.
 */
export function fillPlotLegend(box, runs, threshold, toggle) {
  const values = runs.map(() => el('span', { class: 'values' }));
  const items = runs.map((r, k) => {
    const c = cssFromRgb(r.rgb);
    return el('span', { class: 'run-group' }, [
      el('span', { class: 'run-name', style: { color: c }, text: r.name }),
      legendItem('sw-line', { background: c }, '|F_t|'),
      legendItem('sw-dash', { color: cssFromRgb(r.rgb, 0.25) }, 'F_t x'),
      legendItem('sw-dot', { color: cssFromRgb(r.rgb, 0.25) }, 'F_t y'),
      legendItem('sw-span', { background: cssFromRgb(r.rgb, 0.6) }, 'APF active'),
      values[k],
    ]);
  });
  items.push(legendItem('sw-dash', { color: '#1d232b' }, `f_threshold ${formatValue(threshold)}`));
  items.push(toggle);
  box.replaceChildren(...items);
  return values;
}

/** The summary table: one column per run, the key fields first. */
export function buildSummary(runs) {
  const keys = [];
  const seen = new Set();
  const add = (k) => {
    if (!seen.has(k)) {
      seen.add(k);
      keys.push(k);
    }
  };
  for (const k of KEY_FIELDS) if (runs.some((r) => k in r.summary)) add(k);
  for (const r of runs) for (const k of Object.keys(r.summary)) add(k);

  const head = el('tr', {}, [el('th', { text: 'field' }), ...runs.map((r) => el('th', {}, [
    el('span', { class: 'swatch', style: { background: cssFromRgb(r.rgb) } }),
    el('span', { class: 'run-name', style: { color: cssFromRgb(r.rgb) }, text: r.name }),
    r.method && r.method !== r.name ? el('div', { class: 'run-method', text: r.method }) : null,
  ]))]);
  const body = keys.map((k) => el('tr', { class: KEY_FIELDS.includes(k) ? 'key-field' : null }, [
    el('td', { class: 'field', text: k }),
    ...runs.map((r) => {
      const v = r.summary[k];
      // Long text (a message) wraps; numbers and short words stay on one line.
      const long = typeof v === 'string' && v.length > 14 && k !== 'status';
      return el('td', { class: long ? 'value long' : 'value' }, [k === 'status' ? statusBadge(v) : formatValue(v)]);
    }),
  ]));
  return el('table', { class: 'summary' }, [el('thead', {}, head), el('tbody', {}, body)]);
}

/** The values of each run at the current time; update(t, origin) refreshes them. */
export class NowTable {
  constructor(runs) {
    this.runs = runs;
    this.cells = runs.map(() => ({ pos: el('td'), yaw: el('td'), f: el('td'), apf: el('td'), log: el('td') }));
    const row = (label, key) => el('tr', {}, [el('td', { class: 'field', text: label }), ...this.cells.map((c) => c[key])]);
    this.table = el('table', { class: 'summary now' }, [
      el('thead', {}, el('tr', {}, [el('th', { text: 'at time t' }), ...runs.map((r) => el('th', {}, [
        el('span', { class: 'run-name', style: { color: cssFromRgb(r.rgb) }, text: r.name })]))])),
      el('tbody', {}, [row('position W (m)', 'pos'), row('yaw (deg)', 'yaw'), row('|F_t|', 'f'), row('APF', 'apf'), row('log', 'log')]),
    ]);
  }

  update(t, origin) {
    this.runs.forEach((r, k) => {
      const c = this.cells[k];
      c.pos.textContent = r.pos.map((v, j) => (v + origin[j]).toFixed(2)).join(', ');
      c.yaw.textContent = ((r.rpy[2] * 180) / Math.PI).toFixed(1);
      c.f.textContent = formatValue(r.log.ftNorm[r.row]);
      const on = r.log.active[r.row] === 1;
      c.apf.replaceChildren(el('span', { class: `badge ${on ? 'status-bad' : 'status-other'}`, text: on ? 'active' : 'off' }));
      const end = r.log.t[r.log.count - 1];
      c.log.textContent = t > end + 1e-9 ? `ended at ${end.toFixed(2)} s` : `ends at ${end.toFixed(2)} s`;
    });
  }
}

/** Facts about the scene: origin, threshold, obstacles, log rate, LiDAR. */
export function buildFacts({ origin, threshold, obstacleCount, movingCount, runs }) {
  const cloud = runs.map((r) => r.cloud).find((c) => !c.empty);
  const lidar = cloud ? `${cloud.source === 'saved' ? 'saved scans' : 'last scan only'}${cloud.note ? `: ${cloud.note}` : ''}` : 'none';
  const facts = [
    ['origin W (m)', origin.map((v) => formatValue(v)).join(', ')],
    ['f_threshold', formatValue(threshold)],
    ['obstacles', `${obstacleCount}${movingCount ? ` (${movingCount} moving)` : ''}`],
    ['log rate', runs.map((r) => `${formatValue(r.log.rateHz)} Hz`).join(', ')],
    ['LiDAR', lidar],
  ];
  return el('dl', { class: 'facts' }, facts.flatMap(([k, v]) => [el('dt', { text: k }), el('dd', { text: v })]));
}
