// A small Markdown renderer for report.md (headings, paragraphs, pipe tables,
// lists, fenced code; inline code, bold, italics and links). It builds DOM
// nodes, never HTML strings, so the text cannot inject markup.
import { el } from './ui.js';

const INLINE = /(`[^`]+`)|(\*\*[^*]+\*\*)|(\*[^*\s][^*]*\*)|(\[[^\]]+\]\([^)\s]+\))/g;

function safeHref(href) {
  return /^\s*(javascript|data|vbscript):/i.test(href) ? null : href;
}

/** Inline Markdown as an array of nodes. */
export function inline(text) {
  const out = [];
  let last = 0;
  for (const m of text.matchAll(INLINE)) {
    if (m.index > last) out.push(document.createTextNode(text.slice(last, m.index)));
    const s = m[0];
    if (m[1]) out.push(el('code', { text: s.slice(1, -1) }));
    else if (m[2]) out.push(el('strong', {}, inline(s.slice(2, -2))));
    else if (m[3]) out.push(el('em', {}, inline(s.slice(1, -1))));
    else {
      const close = s.indexOf('](');
      const href = safeHref(s.slice(close + 2, -1));
      const label = inline(s.slice(1, close));
      out.push(href ? el('a', { href }, label) : el('span', {}, label));
    }
    last = m.index + s.length;
  }
  if (last < text.length) out.push(document.createTextNode(text.slice(last)));
  return out;
}

function splitRow(line) {
  let s = line.trim();
  if (s.startsWith('|')) s = s.slice(1);
  if (s.endsWith('|') && !s.endsWith('\\|')) s = s.slice(0, -1);
  return s.split(/(?<!\\)\|/).map((c) => c.trim().replace(/\\\|/g, '|'));
}

const isSeparator = (line) => /^\s*\|?\s*:?-{2,}:?\s*(\|\s*:?-{2,}:?\s*)*\|?\s*$/.test(line);
const looksNumeric = (s) => /^[-+]?[\d.]+(\s*[-+\u2013(\[].*)?%?$/.test(s);

function table(lines) {
  const head = splitRow(lines[0]);
  const body = lines.slice(isSeparator(lines[1] || '') ? 2 : 1).map(splitRow);
  return el('table', {}, [
    el('thead', {}, el('tr', {}, head.map((c) => el('th', {}, inline(c))))),
    el('tbody', {}, body.map((row) => el('tr', {}, row.map((c) => el('td', { class: looksNumeric(c) ? 'num' : null }, inline(c)))))),
  ]);
}

/** Renders Markdown text into a container element. */
export function renderMarkdown(text, container) {
  const lines = String(text || '').replace(/\r\n?/g, '\n').split('\n');
  let i = 0;
  while (i < lines.length) {
    const line = lines[i];
    if (/^\s*$/.test(line)) {
      i++;
    } else if (/^```/.test(line)) {
      const code = [];
      for (i++; i < lines.length && !/^```/.test(lines[i]); i++) code.push(lines[i]);
      i++;
      container.appendChild(el('pre', { text: code.join('\n') }));
    } else if (/^#{1,6}\s/.test(line)) {
      const level = Math.min(3, line.match(/^#+/)[0].length);
      container.appendChild(el(`h${level}`, {}, inline(line.replace(/^#+\s*/, ''))));
      i++;
    } else if (/^\s*\|/.test(line)) {
      const rows = [];
      for (; i < lines.length && /^\s*\|/.test(lines[i]); i++) rows.push(lines[i]);
      container.appendChild(table(rows));
    } else if (/^\s*([-*]|\d+\.)\s/.test(line)) {
      const ordered = /^\s*\d+\./.test(line);
      const items = [];
      for (; i < lines.length && /^\s*([-*]|\d+\.)\s/.test(lines[i]); i++) items.push(lines[i].replace(/^\s*([-*]|\d+\.)\s+/, ''));
      container.appendChild(el(ordered ? 'ol' : 'ul', {}, items.map((it) => el('li', {}, inline(it)))));
    } else {
      const para = [];
      for (; i < lines.length && !/^\s*$/.test(lines[i]) && !/^(#{1,6}\s|```|\s*\|)/.test(lines[i]); i++) para.push(lines[i]);
      container.appendChild(el('p', {}, inline(para.join(' '))));
    }
  }
}
