// Compare: two finished jobs, the gate's verdict table and the paired plot, from the same gate
// code as `mcbench gate` (GET /v1/compare?baseline=ID&current=ID). Without both ids, a form
// to pick them.
import {api, enc} from './api.js';
import {h, fill, link, num, table, errorBox, when} from './dom.js';
import {go} from './nav.js';
import {renderPlots} from './plots.js';

export async function compareView(main, _params, query) {
  const baseline = query.get('baseline') || '', current = query.get('current') || '';
  const page = await api('/v1/jobs?status=succeeded&page_size=100');
  const options = (sel) => page.jobs.map((j) => h('option', {value: j.id, selected: j.id === sel},
                                                 `${j.name} (${when(j.created_at)})`));
  const bSel = h('select', {id: 'baseline', name: 'baseline'}, h('option', {value: ''}, '—'), options(baseline));
  const cSel = h('select', {id: 'current', name: 'current'}, h('option', {value: ''}, '—'), options(current));
  const form = h('form', {class: 'toolbar', id: 'compare-pick'},
    h('label', {for: 'baseline'}, 'Baseline'), bSel,
    h('label', {for: 'current'}, 'Current'), cSel,
    h('button', {type: 'submit', class: 'primary'}, 'Compare'));
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    if (bSel.value && cSel.value) go(`/compare?baseline=${enc(bSel.value)}&current=${enc(cSel.value)}`);
  });
  const out = h('div', {id: 'compare-body'});
  fill(main, h('h1', {}, 'Compare two jobs'), form, out);
  if (!baseline || !current) {
    fill(out, h('p', {class: 'help'}, 'Pick a baseline and a current job: the gate checks every metric of every ' +
                                     'point of the current job against the baseline\'s.'));
    return;
  }
  let report;
  try {
    report = await api(`/v1/compare?baseline=${enc(baseline)}&current=${enc(current)}`);
  } catch (err) {
    fill(out, errorBox(`Could not compare: ${err.message}`));
    return;
  }
  const plots = h('div', {class: 'plot-groups', id: 'compare-plots'});
  const rows = (report.rows || []).map((r) => ({
    attrs: {class: r.fails ? 'fails' : null, 'data-verdict': r.verdict},
    cells: [r.metric, r.point,
            num(r.baseline), num(r.current), num(r.change),
            r.ci95 ? `${num(r.ci95[0])} … ${num(r.ci95[1])}` : '–', r.tolerance || '–',
            h('span', {class: `verdict verdict-${r.verdict}`}, r.verdict)]}));
  fill(out,
    h('p', {class: `overall verdict-${report.verdict}`, id: 'overall-verdict'},
      `Verdict: ${report.verdict}`,
      ` · ${report.regressions} accuracy regression${report.regressions === 1 ? '' : 's'}`,
      report.timing_regressions ? ` · ${report.timing_regressions} timing` : '',
      report.paired ? ' · paired (same seeds)' : ' · unpaired'),
    h('p', {class: 'crumbs'}, 'Baseline ', link(`/jobs/${enc(baseline)}`, report.baseline || baseline),
      ', current ', link(`/jobs/${enc(current)}`, report.current || current)),
    (report.warnings || []).map((w) => h('p', {class: 'warning'}, w)),
    h('section', {'aria-labelledby': 'paired-title'}, h('h2', {id: 'paired-title'}, 'Paired plot'), plots),
    h('section', {'aria-labelledby': 'verdicts-title'}, h('h2', {id: 'verdicts-title'}, 'Verdicts'),
      table('Gate verdicts, one row per metric and point',
            ['Metric', 'Point', 'Baseline', 'Current', 'Change', '95% interval of change', 'Tolerance', 'Verdict'],
            rows, {class: 'verdicts'})));
  await renderPlots(plots, report.plots || [], (href) => api(href));
}
