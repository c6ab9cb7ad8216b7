// The batch page (FORMAT.md, kind "batch"): results.csv as a sortable,
// filterable table whose rows link to their replays, and report.md below.
// Exposes window.apfsimReport for the browser test.
import { readPageData } from './decode.js';
import { renderMarkdown } from './markdown.js';
import { el, formatValue, showFatal, statusBadge } from './ui.js';

// The columns offered as filters (when results.csv has them), with their select's id.
const FILTERS = ['scenario', 'method', 'status'];

const isNumber = (s) => s !== '' && Number.isFinite(Number(s)) && !/^(true|false)$/i.test(s);

/** A relative path as an href: each segment percent-encoded, so '#', '?' or '%' in a name stay part of it. */
function relativeHref(path) {
  return String(path).split('/').map(encodeURIComponent).join('/');
}

/** Whether every non-empty cell of column c is a number (and at least one is). */
function numericColumn(rows, c) {
  let any = false;
  for (const r of rows) {
    const s = r[c] === undefined ? '' : String(r[c]).trim();
    if (s === '') continue;
    if (!isNumber(s)) return false;
    any = true;
  }
  return any;
}

/** Compares cells for sorting: empty cells last in either direction. */
function compareCells(a, b, numeric, dir) {
  const ea = a === '' || a === undefined;
  const eb = b === '' || b === undefined;
  if (ea || eb) return ea === eb ? 0 : ea ? 1 : -1;
  const d = numeric ? Number(a) - Number(b) : String(a).localeCompare(String(b), undefined, { numeric: true });
  return dir * d;
}

/** A table cell: numbers shown to 3 decimals (the whole value in the tooltip), the status as a badge. */
function cell(text, numeric, isStatus) {
  if (isStatus) return el('td', {}, statusBadge(text));
  if (!numeric || text === '') return el('td', { class: numeric ? 'numeric' : null, text });
  const shown = formatValue(Number(text));
  return el('td', { class: 'numeric', title: shown === text ? null : text, text: shown });
}

function main() {
  const data = readPageData();
  if (data.kind !== 'batch') throw new Error(`apfsim: report.js cannot show kind "${data.kind}"`);
  const columns = Array.isArray(data.columns) ? data.columns.map(String) : [];
  const rows = (Array.isArray(data.rows) ? data.rows : []).map((r) => r.map((c) => (c === null ? '' : String(c))));
  const replays = Array.isArray(data.replays) ? data.replays : [];
  const numeric = columns.map((_, c) => numericColumn(rows, c));
  const statusCol = columns.indexOf('status');

  // --- filters
  const filters = FILTERS.map((name) => ({ name, col: columns.indexOf(name) }))
    .filter((f) => f.col >= 0)
    .map((f) => {
      const values = [...new Set(rows.map((r) => r[f.col]))].sort((a, b) => a.localeCompare(b, undefined, { numeric: true }));
      f.select = el('select', { id: `filter-${f.name}`, 'aria-label': `filter by ${f.name}` }, [
        el('option', { value: '', text: 'all' }),
        ...values.map((v) => el('option', { value: v, text: v === '' ? '(empty)' : v })),
      ]);
      return f;
    });
  const count = el('span', { class: 'count', id: 'row-count' });

  // --- table
  const sort = { col: -1, dir: 1 };
  const headCells = columns.map((name, c) => el('th', { class: numeric[c] ? 'numeric' : null, title: `sort by ${name}`, 'data-col': String(c) }, [name, el('span', { class: 'arrow' })]));
  const tbody = el('tbody');
  const table = el('table', { class: 'results', id: 'results' }, [
    el('thead', {}, el('tr', {}, [el('th', { class: 'replay-col', text: 'replay' }), ...headCells])),
    tbody,
  ]);
  // Rows are built once; sorting and filtering only reorder and hide them.
  const rowEls = rows.map((r, i) => el('tr', { 'data-row': String(i) }, [
    el('td', {}, replays[i] ? el('a', { href: relativeHref(replays[i]), title: String(replays[i]) }, 'view \u25b8') : el('span', { class: 'none', text: '\u2014' })),
    ...columns.map((_, c) => cell(r[c] === undefined ? '' : r[c], numeric[c], c === statusCol)),
  ]));
  let shown = 0;

  const refresh = () => {
    const order = rows.map((_, i) => i);
    if (sort.col >= 0) {
      order.sort((a, b) => compareCells(rows[a][sort.col], rows[b][sort.col], numeric[sort.col], sort.dir) || a - b);
    }
    const visible = order.filter((i) => filters.every((f) => f.select.value === '' || rows[i][f.col] === f.select.value));
    tbody.replaceChildren(...visible.map((i) => rowEls[i]));
    shown = visible.length;
    count.textContent = `${shown} of ${rows.length} runs`;
    headCells.forEach((th, c) => {
      th.lastChild.textContent = c === sort.col ? (sort.dir > 0 ? '\u25b2' : '\u25bc') : '';
      th.setAttribute('aria-sort', c === sort.col ? (sort.dir > 0 ? 'ascending' : 'descending') : 'none');
    });
  };

  headCells.forEach((th, c) => th.addEventListener('click', () => {
    if (sort.col === c) sort.dir = -sort.dir;
    else {
      sort.col = c;
      sort.dir = 1;
    }
    refresh();
  }));
  for (const f of filters) f.select.addEventListener('change', refresh);

  // --- page
  const md = el('section', { class: 'report-md' });
  if (data.report_md) renderMarkdown(data.report_md, md);
  const withReplay = replays.filter((r) => r).length;
  document.body.appendChild(el('div', { class: 'report-page' }, [
    el('header', { class: 'topbar' }, [
      el('h1', { text: data.title || 'apfsim batch' }),
      el('span', { class: 'tag', text: 'batch' }),
      el('span', { class: 'brand', text: `${rows.length} runs \u00b7 ${withReplay} with a replay \u00b7 apfsim view` }),
    ]),
    el('div', { class: 'report-body' }, [
      el('div', { class: 'filters' }, [
        ...filters.map((f) => el('label', { for: f.select.id }, [f.name, f.select])),
        el('button', {
          class: 'btn',
          type: 'button',
          text: 'Clear filters',
          onclick: () => {
            for (const f of filters) f.select.value = '';
            refresh();
          },
        }),
        count,
      ]),
      el('div', { class: 'table-wrap' }, table),
      md,
    ]),
  ]));
  refresh();

  window.apfsimReport = { ready: true, rows: () => shown };
}

try {
  main();
} catch (err) {
  showFatal(err);
}
