// Job: status and live progress while it runs; once finished, the summary table (every metric
// of every point with its 95% interval and unit), the plots of GET /v1/jobs/{id}/plots that
// the plot filter (plot_filter.js, in the address) shows, timing per point, links to each
// point's trials, and a comparison with another job.
import {api, enc} from './api.js';
import {h, fill, link, num, when, duration, paramsText, statusBadge, progressBar, table,
        errorBox} from './dom.js';
import {go, poll} from './nav.js';
import {renderPlots} from './plots.js';
import {metricInfo} from './metric_info.js';
import {filterFromQuery, filterQuery, filterControls, shown} from './plot_filter.js';

export async function jobView(main, [id], query) {
  const head = h('section', {class: 'job-head', 'aria-live': 'polite'});
  const body = h('div', {id: 'job-body'});
  fill(main, head, body);
  let shown = false;
  const load = async () => {
    const job = await api(`/v1/jobs/${enc(id)}`);
    document.title = `${job.name} · mcbench`;
    renderHead(head, job, load);
    const finished = !['queued', 'running'].includes(job.status);
    if (finished && !shown) {
      shown = true;
      await renderFinished(body, job, query);
    }
    return !finished;
  };
  const running = await load();
  return running ? poll(load, 1000) : undefined;
}

function renderHead(head, job, reload) {
  const active = job.status === 'queued' || job.status === 'running';
  const cancel = active ? h('button', {type: 'button', id: 'cancel-job', onclick: async (e) => {
    e.target.disabled = true;
    try { await api(`/v1/jobs/${enc(job.id)}/cancel`, {method: 'POST'}); } catch (err) { alert(err.message); }
    reload();
  }}, 'Cancel job') : null;
  const p = job.progress || {};
  fill(head,
    h('div', {class: 'title-row'}, h('h1', {}, job.name), statusBadge(job.status), cancel),
    h('dl', {class: 'facts'},
      h('dt', {}, 'Job'), h('dd', {}, h('code', {}, job.id)),
      h('dt', {}, 'Progress'), h('dd', {}, progressBar(job, 'Trials done'),
        active && p.eta_s ? ` about ${Math.ceil(p.eta_s)} s left` : ''),
      h('dt', {}, 'Created'), h('dd', {}, when(job.created_at)),
      h('dt', {}, 'Started'), h('dd', {}, when(job.started_at)),
      h('dt', {}, 'Duration'), h('dd', {}, duration(job.started_at, job.finished_at))),
    job.error ? errorBox(job.error) : null);
}

async function renderFinished(body, job, query) {
  let result;
  try {
    result = await api(`/v1/jobs/${enc(job.id)}/result`);
  } catch (err) {
    fill(body, h('p', {class: 'empty'}, `No result: ${err.message}`));
    return;
  }
  const units = await metricInfo();
  const plots = h('div', {class: 'plot-groups', id: 'job-plots'});
  const filterSlot = h('div');
  fill(body,
    h('section', {'aria-labelledby': 'plots-title'}, h('h2', {id: 'plots-title'}, 'Plots'), filterSlot, plots),
    summarySection(job, result, units),
    timingSection(result),
    compareSection(job));
  const list = await api(`/v1/jobs/${enc(job.id)}/plots`);
  if (list.plots.length === 0) {
    fill(plots, h('p', {class: 'empty'}, 'This job has no plots.'));
    plots.dataset.rendered = 'true';
    return;
  }
  const load = (href) => api(href);
  const cache = new Map();
  const filter = filterFromQuery(query, list.plots);
  const draw = () => {
    const entries = shown(list.plots, filter);
    if (entries.length > 0) return renderPlots(plots, entries, load, cache);
    fill(plots, h('p', {class: 'empty'}, 'No plot matches the filter: choose a metric or a plot kind above.'));
    plots.mcbGeneration = (plots.mcbGeneration || 0) + 1;
    plots.dataset.plotCount = '0';
    plots.dataset.rendered = 'true';
    return undefined;
  };
  // A change is a new address (back returns to the previous filter), without reloading the page.
  fill(filterSlot, filterControls(filter, list.plots, () => {
    const q = filterQuery(filter);
    history.pushState(null, '', `/jobs/${enc(job.id)}${q ? `?${q}` : ''}`);
    draw();
  }));
  await draw();
}

function trialLinks(job, point) {
  const n = Math.min(point.trials || 0, 5);
  return h('span', {class: 'trial-links'}, 'trials ',
    Array.from({length: n}, (_, k) => [link(`/jobs/${enc(job.id)}/points/${point.index}/trials/${k}`,
                                            String(k)), ' ']),
    point.trials > n ? '…' : '');
}

const kOpenPoints = 4;
const kHeadlineMetric = 'position_rmse';

// "position_rmse 0.0123 m [0.011, 0.013]" for a folded point's summary line.
function headline(pt, units) {
  const m = (pt.metrics || {})[kHeadlineMetric];
  if (!m) return null;
  const unit = (units.get(kHeadlineMetric) || {}).unit || '';
  return h('span', {class: 'headline'}, `${kHeadlineMetric} ${num(m.mean, unit)}` +
           (m.ci95 ? ` [${num(m.ci95[0])}, ${num(m.ci95[1])}]` : ''));
}

function summarySection(job, result, units) {
  const points = result.points || [];
  const sections = points.map((pt) => {
    const rows = Object.entries(pt.metrics || {}).map(([name, m]) => {
      const info = units.get(name) || {};
      const unit = info.unit || '';
      return {cells: [h('span', {title: info.doc || ''}, name), num(m.mean),
                      m.ci95 ? `${num(m.ci95[0])} … ${num(m.ci95[1])}` : '–', num(m.std), num(m.p50),
                      num(m.p95), num(m.max), String(m.n ?? '–'), unit]};
    });
    const f = pt.failures || {};
    const caption = points.length > 1 ? `Point ${pt.index}: ${paramsText(pt.params)}` : 'Summary';
    // A long sweep's points start folded; a few points start open.
    return h('details', {class: 'point', 'data-point': pt.index, open: points.length <= kOpenPoints},
      h('summary', {}, h('span', {class: 'point-name'}, points.length > 1 ? `Point ${pt.index}` : 'All trials'),
        h('span', {class: 'params'}, points.length > 1 ? paramsText(pt.params) : ''),
        headline(pt, units)),
      h('p', {class: 'point-facts'}, `${pt.trials} trials · lost ${f.lost ?? 0} · diverged ${f.diverged ?? 0} · errors ${f.errors ?? 0} · `,
        trialLinks(job, pt)),
      table(caption, ['Metric', 'Mean', '95% interval', 'Std', 'p50', 'p95', 'Max', 'n', 'Unit'], rows,
            {class: 'summary'}));
  });
  return h('section', {'aria-labelledby': 'summary-title', id: 'summary'},
    h('h2', {id: 'summary-title'}, 'Summary'),
    h('p', {class: 'help'}, `${points.length} point${points.length === 1 ? '' : 's'} × ${result.trials} trials, seed ${result.seed}` +
      (result.sweep ? `, ${result.sweep.method} sweep` : '') + '. The interval is the 95% confidence interval of the mean.'),
    sections);
}

function timingSection(result) {
  const rows = (result.points || []).map((pt) => {
    const t = pt.timing || {};
    return {cells: [String(pt.index), paramsText(pt.params), num(t.trials_per_s), num(t.particle_steps_per_s),
                    num(t.step_ns && t.step_ns.p50), num(t.step_ns && t.step_ns.p99),
                    num(t.trial_wall_s && (t.trial_wall_s.mean ?? t.trial_wall_s.p50)), num(t.wall_s)]};
  });
  const e = result.engine || {};
  return h('section', {'aria-labelledby': 'timing-title', id: 'timing'},
    h('h2', {id: 'timing-title'}, 'Timing'),
    table('Timing per point', ['Point', 'Parameters', 'Trials/s', 'Particle-steps/s', 'Step p50 (ns)',
                               'Step p99 (ns)', 'Trial wall (s)', 'Wall (s)'], rows, {class: 'timing'}),
    h('p', {class: 'help'}, `mcbench ${e.version ?? ''} (${e.git_revision ?? ''}, ${e.build_type ?? ''}), ` +
      `${e.threads ?? '?'} threads on ${e.cpu ?? 'unknown CPU'}; whole job ${num(result.timing && result.timing.wall_s, 's')}.`));
}

function compareSection(job) {
  const select = h('select', {id: 'compare-with', name: 'current'}, h('option', {value: ''}, 'Loading jobs…'));
  const button = h('button', {type: 'submit'}, 'Compare');
  const form = h('form', {class: 'toolbar', id: 'compare-form'},
    h('label', {for: 'compare-with'}, `Compare ${job.name} against the baseline`), select, button);
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    if (select.value) go(`/compare?baseline=${enc(select.value)}&current=${enc(job.id)}`);
  });
  api('/v1/jobs?status=succeeded&page_size=100').then((page) => {
    const others = page.jobs.filter((j) => j.id !== job.id);
    fill(select, others.length ? others.map((j) => h('option', {value: j.id}, `${j.name} (${when(j.created_at)})`))
                               : h('option', {value: ''}, 'no other finished job'));
  }).catch((err) => fill(select, h('option', {value: ''}, err.message)));
  return h('section', {'aria-labelledby': 'compare-title'}, h('h2', {id: 'compare-title'}, 'Compare'), form);
}
