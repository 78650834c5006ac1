// Small DOM and formatting helpers shared by the views. No state.

// h('a', {href: '/x', class: 'btn'}, 'text', child...): an element with attributes and children.
// Attributes starting with "on" are listeners; null/undefined/false attributes are left out.
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === null || v === undefined || v === false) continue;
    if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
    else if (k === 'dataset') Object.assign(el.dataset, v);
    else el.setAttribute(k, v === true ? '' : String(v));
  }
  append(el, children);
  return el;
}

function append(el, children) {
  for (const c of children.flat(Infinity)) {
    if (c === null || c === undefined || c === false) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
}

// Replaces the children of `el`.
export function fill(el, ...children) {
  el.replaceChildren();
  append(el, children);
  return el;
}

// A link handled by the page's router (app.js listens for clicks on a[data-route]).
export function link(href, ...children) {
  return h('a', {href, 'data-route': ''}, ...children);
}

// 3 significant digits, with a unit when given; "–" for missing values.
export function num(v, unit = '') {
  if (v === null || v === undefined || Number.isNaN(v)) return '–';
  if (typeof v !== 'number') return String(v);
  let s;
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e6 || a < 1e-3)) s = v.toExponential(2);
  else if (Number.isInteger(v)) s = String(v);
  else s = v.toPrecision(3).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '');
  return unit ? `${s} ${unit}` : s;
}

export function when(iso) {
  if (!iso) return '–';
  const d = new Date(iso);
  return Number.isNaN(d.getTime()) ? iso : d.toLocaleString([], {dateStyle: 'medium', timeStyle: 'medium'});
}

// Duration between two ISO times (or until now when `to` is missing), as "1 h 02 min", "3.4 s".
export function duration(from, to) {
  if (!from) return '–';
  const ms = (to ? new Date(to) : new Date()) - new Date(from);
  if (!(ms >= 0)) return '–';
  const s = ms / 1000;
  if (s < 60) return `${s.toFixed(1)} s`;
  const m = Math.floor(s / 60);
  if (m < 60) return `${m} min ${String(Math.round(s - 60 * m)).padStart(2, '0')} s`;
  return `${Math.floor(m / 60)} h ${String(m % 60).padStart(2, '0')} min`;
}

// "filter.particles=100, filter.fusion=blue"; "(no sweep)" for an empty map.
export function paramsText(params) {
  const entries = Object.entries(params || {});
  if (entries.length === 0) return 'all trials';
  return entries.map(([k, v]) => `${k} = ${typeof v === 'string' ? v : JSON.stringify(v)}`).join(', ');
}

export function statusBadge(status) {
  return h('span', {class: `badge status-${status}`}, status);
}

// A labelled <progress> bar with "done / total" beside it.
export function progressBar(job, label) {
  const p = job.progress || {};
  const total = p.trials_total || 0, done = p.trials_done || 0;
  return h('span', {class: 'progress'},
           h('progress', {max: total || 1, value: done, 'aria-label': label}),
           h('span', {class: 'progress-text'}, `${done} / ${total}`));
}

// A table from a header row and body rows (arrays of cells: strings or nodes).
export function table(caption, head, rows, attrs = {}) {
  return h('div', {class: 'table-wrap', tabindex: '0', role: 'region', 'aria-label': caption},
           h('table', attrs,
             h('caption', {}, caption),
             h('thead', {}, h('tr', {}, head.map((c) => h('th', {scope: 'col'}, c)))),
             h('tbody', {}, rows.map((r) => h('tr', r.attrs || {}, (r.cells || r).map((c, i) =>
               i === 0 && !r.plainFirst ? h('th', {scope: 'row'}, c)
                                        : h('td', {'data-label': head[i] || null}, c)))))));
}

export function errorBox(message) {
  return h('p', {class: 'error', role: 'alert'}, message);
}
