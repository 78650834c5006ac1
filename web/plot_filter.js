// The Job page's plot filter: which metrics and which plot kinds show. A sweep has a few plots
// per metric (about 40 for the demo sweep); by default only the headline metric's plots and
// the timing show, the rest one click away. The choice is in the address, so a filtered view
// can be bookmarked:
//   ?metrics=all | ?metrics=NAME,NAME   (default: position_rmse, else the first metric)
//   ?kinds=KIND,KIND                    (default: every kind)
// A plot without a metric (timing) is chosen by its kind alone.
import {h} from './dom.js';
import {kKindTitles} from './plots.js';

export const kDefaultMetric = 'position_rmse';

// The names in the order the plots first have them.
function distinct(values) {
  return [...new Set(values.filter(Boolean))];
}

// {metrics: Set, kinds: Set} from the query string, for the job's plot entries.
export function filterFromQuery(query, entries) {
  const metrics = distinct(entries.map((e) => e.metric));
  const kinds = distinct(entries.map((e) => e.kind));
  const list = (name) => (query.get(name) || '').split(',').map((s) => s.trim()).filter(Boolean);
  let chosen;
  if (query.get('metrics') === 'all') chosen = metrics;
  else if (query.has('metrics')) chosen = list('metrics');
  else chosen = metrics.includes(kDefaultMetric) ? [kDefaultMetric] : metrics.slice(0, 1);
  return {metrics: new Set(chosen), kinds: new Set(query.has('kinds') ? list('kinds') : kinds),
          allMetrics: metrics, allKinds: kinds};
}

export function shown(entries, filter) {
  return entries.filter((e) => filter.kinds.has(e.kind) && (!e.metric || filter.metrics.has(e.metric)));
}

// The query string of a filter: defaults are left out, so the plain address is the default view.
export function filterQuery(filter) {
  const q = new URLSearchParams();
  const defaults = filterFromQuery(new URLSearchParams(), filter.allMetrics.map((m) => ({metric: m})));
  const same = (a, b) => a.size === b.size && [...a].every((x) => b.has(x));
  if (!same(filter.metrics, defaults.metrics)) {
    q.set('metrics', filter.allMetrics.every((m) => filter.metrics.has(m)) ? 'all'
                     : filter.allMetrics.filter((m) => filter.metrics.has(m)).join(','));
  }
  if (!filter.allKinds.every((k) => filter.kinds.has(k)))
    q.set('kinds', filter.allKinds.filter((k) => filter.kinds.has(k)).join(','));
  return q.toString();
}

// The controls: a checkbox per metric and per kind, "All metrics" and "Default" buttons, and a
// count. `onChange(filter)` runs after every change.
export function filterControls(filter, entries, onChange) {
  const count = h('p', {class: 'help', id: 'plot-filter-count', 'aria-live': 'polite'});
  const boxes = {metrics: new Map(), kinds: new Map()};
  const update = () => {
    for (const [m, box] of boxes.metrics) box.checked = filter.metrics.has(m);
    for (const [k, box] of boxes.kinds) box.checked = filter.kinds.has(k);
    count.textContent = `Showing ${shown(entries, filter).length} of ${entries.length} plots.`;
  };
  const changed = () => { update(); onChange(filter); };
  const box = (group, value, label, title) => {
    const id = `show-${group}-${value}`;
    const input = h('input', {type: 'checkbox', id, name: group, value});
    input.addEventListener('change', () => {
      if (input.checked) filter[group].add(value); else filter[group].delete(value);
      changed();
    });
    boxes[group].set(value, input);
    return h('span', {class: 'check'}, input, h('label', {for: id, title: title || null}, label));
  };
  const all = h('button', {type: 'button', id: 'metrics-all', class: 'small'}, 'All metrics');
  all.addEventListener('click', () => { filter.metrics = new Set(filter.allMetrics); changed(); });
  const reset = h('button', {type: 'button', id: 'metrics-default', class: 'small'}, 'Default view');
  reset.addEventListener('click', () => {
    const d = filterFromQuery(new URLSearchParams(), entries);
    filter.metrics = d.metrics;
    filter.kinds = d.kinds;
    changed();
  });
  const form = h('form', {class: 'plot-filter', id: 'plot-filter', 'aria-label': 'Which plots show'},
    h('fieldset', {},
      h('legend', {}, 'Metrics'),
      h('div', {class: 'checks'}, filter.allMetrics.map((m) => box('metrics', m, m)), all, reset)),
    filter.allKinds.length > 1
      ? h('fieldset', {},
          h('legend', {}, 'Plot kinds'),
          h('div', {class: 'checks'}, filter.allKinds.map((k) => box('kinds', k, k, kKindTitles[k]))))
      : null,
    count);
  form.addEventListener('submit', (e) => e.preventDefault());
  update();
  return form;
}
