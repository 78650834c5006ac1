// Trial: one trial of one point, recomputed on demand by the server: its trace plots (error
// with the filter's own ±2σ band, NEES with the chi-square band, the planar path over the map),
// the trial's metric values, and links to its neighbours and to the trace as CSV.
import {api, enc} from './api.js';
import {h, fill, link, num, paramsText, table, errorBox} from './dom.js';
import {go} from './nav.js';
import {renderPlots} from './plots.js';
import {metricInfo} from './metric_info.js';

export async function trialView(main, [id, pointText, trialText]) {
  const point = Number(pointText), trial = Number(trialText);
  const [job, result, units] = await Promise.all([
    api(`/v1/jobs/${enc(id)}`), api(`/v1/jobs/${enc(id)}/result`), metricInfo()]);
  const pt = (result.points || [])[point];
  const base = `/jobs/${enc(id)}`;
  const trialHref = (p, k) => `${base}/points/${p}/trials/${k}`;
  document.title = `${job.name} point ${point} trial ${trial} · mcbench`;

  const pointInput = h('input', {id: 'trial-point', name: 'point', type: 'number', min: 0,
                                 max: (result.points || []).length - 1, value: point, inputmode: 'numeric'});
  const trialInput = h('input', {id: 'trial-index', name: 'trial', type: 'number', min: 0,
                                 max: pt ? pt.trials - 1 : 0, value: trial, inputmode: 'numeric'});
  const picker = h('form', {class: 'toolbar', id: 'trial-form'},
    h('label', {for: 'trial-point'}, 'Point'), pointInput,
    h('label', {for: 'trial-index'}, 'Trial'), trialInput,
    h('button', {type: 'submit'}, 'Show'),
    trial > 0 ? link(trialHref(point, trial - 1), '← Previous trial') : null,
    pt && trial + 1 < pt.trials ? link(trialHref(point, trial + 1), 'Next trial →') : null,
    h('button', {type: 'button', id: 'trace-csv', onclick: () => downloadCsv(id, point, trial)}, 'Trace as CSV'));
  picker.addEventListener('submit', (e) => {
    e.preventDefault();
    go(trialHref(Number(pointInput.value) || 0, Number(trialInput.value) || 0));
  });

  const plots = h('div', {class: 'plot-groups', id: 'trial-plots'}, h('p', {class: 'plot-status'}, 'Computing the trace…'));
  fill(main,
    h('p', {class: 'crumbs'}, link(base, `← ${job.name}`)),
    h('h1', {}, `Trial ${trial}`, h('span', {class: 'params'}, pt ? `point ${point}: ${paramsText(pt.params)}` : `point ${point}`)),
    picker,
    h('section', {'aria-labelledby': 'trace-title'}, h('h2', {id: 'trace-title'}, 'Trace'), plots),
    h('section', {'aria-labelledby': 'trial-metrics-title'}, h('h2', {id: 'trial-metrics-title'}, 'Metrics'),
      pt ? trialMetrics(pt, trial, units) : errorBox(`This job has no point ${point}.`)));
  if (!pt) return;
  try {
    const list = await api(`/v1/jobs/${enc(id)}/trace/plots?point=${point}&trial=${trial}`);
    await renderPlots(plots, list.plots, (href) => api(href));
  } catch (err) {
    fill(plots, errorBox(`The trace could not be computed: ${err.message}`));
  }
}

// The trial's own metric values from the result's per_trial columns.
function trialMetrics(pt, trial, units) {
  const per = pt.per_trial || {};
  const at = (per.trial || []).indexOf(trial);
  if (at < 0) return h('p', {class: 'help'}, 'The result keeps no per-trial values for this trial.');
  const rows = Object.keys(pt.metrics || {}).filter((m) => Array.isArray(per[m])).map((m) =>
    ({cells: [m, num(per[m][at]), num(pt.metrics[m].mean), (units.get(m) || {}).unit || '']}));
  return table(`Trial ${trial} against the point's mean`, ['Metric', 'This trial', 'Mean over trials', 'Unit'],
               rows, {class: 'trial-metrics'});
}

async function downloadCsv(id, point, trial) {
  const text = await api(`/v1/jobs/${enc(id)}/trace?point=${point}&trial=${trial}&format=csv`, {as: 'text'});
  const a = h('a', {href: URL.createObjectURL(new Blob([text], {type: 'text/csv'})),
                    download: `trace-${id}-p${point}-t${trial}.csv`});
  document.body.append(a);
  a.click();
  a.remove();
}
