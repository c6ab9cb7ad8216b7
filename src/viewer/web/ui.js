// DOM helpers shared by the replay and batch pages: element creation, value
// formatting and the status badge.

/**
 * Creates an element: el('div', {class: 'x', onclick: f}, [child, 'text']).
 * Attributes starting with "on" become listeners; `text` sets textContent.
 */
export function el(tag, attrs = {}, children = []) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith('on') && typeof v === 'function') e.addEventListener(k.slice(2), v);
    else if (k === 'text') e.textContent = v;
    else if (k === 'style' && typeof v === 'object') Object.assign(e.style, v);
    else e.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of [].concat(children)) {
    if (c === null || c === undefined || c === false) continue;
    e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c);
  }
  return e;
}

/** A summary value for a table cell: numbers to at most 4 significant decimals, null as a dash. */
export function formatValue(v) {
  if (v === null || v === undefined || v === '') return '\u2014';
  if (typeof v === 'number') {
    if (!Number.isFinite(v)) return String(v);
    if (Number.isInteger(v)) return String(v);
    const a = Math.abs(v);
    if (a >= 1000) return v.toFixed(1);
    if (a >= 1) return String(Number(v.toFixed(3)));
    return String(Number(v.toPrecision(3)));
  }
  if (typeof v === 'object') return JSON.stringify(v);
  return String(v);
}

/** The CSS class of a run status: reached_goal, collision, timeout or other. */
export function statusClass(status) {
  const s = String(status || '');
  if (s === 'reached_goal') return 'status-ok';
  if (s === 'collision') return 'status-bad';
  if (s === 'timeout') return 'status-warn';
  return 'status-other';
}

export function statusBadge(status) {
  return el('span', { class: `badge ${statusClass(status)}`, text: String(status || '\u2014') });
}

/** Shows an error in the page (and rethrows it for the console) when the page cannot be built. */
export function showFatal(err) {
  const box = el('div', { class: 'fatal' }, [
    el('strong', { text: 'apfsim viewer: the page could not be built' }),
    el('pre', { text: String((err && err.stack) || err) }),
  ]);
  document.body.appendChild(box);
  throw err;
}
