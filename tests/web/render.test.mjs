// Every plot the server makes, rendered headless with Vega's Node API (vega-lite compile ->
// vega.View(parse(spec), {renderer: 'none'}).toSVG()), each with the marks it announces; and
// the offline HTML report of `mcbench report` opened in Chromium with the network cut off.
import {describe, test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import {execFileSync} from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import {startServer, launchChromium, example, requireWeb, countSceneMarks, mcbench, tempDir,
        screenshotDir, fetchAgainOnClosed} from './support.mjs';

const vega = requireWeb('vega');
const vl = requireWeb('vega-lite');

// Jobs that between them make every kind of plot (docs/dashboard-contract.md): a categorical
// sweep, a 2-D grid with a numeric parameter, one-at-a-time and Morris sensitivity.
const kJobs = {
  categorical: () => ({...example('rail-fusion-sweep'), trials: 20}),
  grid: () => ({...example('lab-pf-sweep'), name: 'render-grid', trials: 3,
                sweep: {method: 'grid', parameters: {'filter.particles': {values: [100, 200, 400]},
                                                     'filter.resampling': {values: ['systematic', 'multinomial']}}}}),
  oat: () => ({...example('rail-ekf'), name: 'render-oat', scenario: 'rail-sim', trials: 10,
               sweep: {method: 'oat', center: {'filter.process_noise_scale': 1, 'filter.sigma_scale': 1},
                       parameters: {'filter.process_noise_scale': {values: [0.5, 1, 2]},
                                    'filter.sigma_scale': {values: [0.5, 1, 2]}}}}),
  morris: () => ({...example('rail-ekf'), name: 'render-morris', scenario: 'rail-sim', trials: 4,
                  sweep: {method: 'morris', trajectories: 4, levels: 4,
                          parameters: {'filter.process_noise_scale': {min: 0.5, max: 2},
                                       'filter.sigma_scale': {min: 0.5, max: 2}}}}),
};

let server;
const finished = {};
before(async () => {
  server = await startServer();
  for (const [key, spec] of Object.entries(kJobs)) {
    const {id} = await server.api('/v1/jobs', {method: 'POST', body: spec()});
    finished[key] = id;
  }
  for (const [key, id] of Object.entries(finished)) {
    const job = await server.waitFinished(id, 300000);
    assert.equal(job.status, 'succeeded', `${key}: ${job.error}`);
  }
});
after(async () => { await server?.stop(); });

// Renders one Vega-Lite spec to SVG headless; returns the counted marks, the items of each
// layer the spec announces in usermeta.mcbench.series (the path's reference, odometry,
// beacons), and the SVG text.
async function renderSpec(spec) {
  const compiled = vl.compile(spec).spec;
  const view = new vega.View(vega.parse(compiled), {renderer: 'none',
                                                    loader: vega.loader({baseURL: server.url})});
  await view.runAsync();
  const svg = await view.toSVG();
  const marks = countSceneMarks(view);
  const series = Object.fromEntries(Object.keys(spec.usermeta?.mcbench?.series || {})
    .map((layer) => [layer, countSceneMarks(view, `${layer}_marks`)]));
  view.finalize();
  return {marks, series, svg};
}

async function checkPlots(what, entries, load) {
  assert.ok(entries.length > 0, `${what}: has plots`);
  const kinds = new Set();
  for (const e of entries) {
    const spec = e.spec || await load(e.href);
    assert.match(spec.$schema, /vega-lite\/v5/, `${what} ${e.name}: a Vega-Lite v5 spec`);
    assert.ok(e.marks > 0, `${what} ${e.name}: announces data marks`);
    const {marks, series, svg} = await renderSpec(spec);
    assert.equal(marks, e.marks, `${what} ${e.name} (${e.kind}): ${marks} marks rendered, ${e.marks} announced`);
    assert.deepEqual(series, spec.usermeta?.mcbench?.series || {}, `${what} ${e.name}: the items of each series`);
    assert.match(svg, /^<svg[^>]*>/, `${what} ${e.name}: an SVG`);
    kinds.add(e.kind);
  }
  return kinds;
}

// At once: Vega renders in this process while Chromium draws the report in its own.
describe('rendering', {concurrency: true}, () => {
  test('every job plot renders headless to SVG with the marks it announces', async () => {
    const kinds = new Set();
    for (const [key, id] of Object.entries(finished)) {
      const {plots} = await server.api(`/v1/jobs/${id}/plots`);
      for (const k of await checkPlots(key, plots, (href) => server.api(href))) kinds.add(k);
    }
    for (const k of ['band', 'errorbar', 'forest', 'heatmap', 'morris', 'tornado', 'distribution', 'timing'])
      assert.ok(kinds.has(k), `some job makes a ${k} plot (made: ${[...kinds].join(', ')})`);
  });

  test('trace plots (rail and planar) and the compare plot render headless with their marks', async () => {
    const rail = await server.api(`/v1/jobs/${finished.categorical}/trace/plots?point=1&trial=3`);
    const railKinds = await checkPlots('rail trace', rail.plots);
    assert.deepEqual([...railKinds].sort(), ['error', 'nees']);
    const planar = await server.api(`/v1/jobs/${finished.grid}/trace/plots?point=0&trial=0`);
    const planarKinds = await checkPlots('planar trace', planar.plots);
    assert.deepEqual([...planarKinds].sort(), ['error', 'nees', 'path']);
    const series = planar.plots.find((p) => p.kind === 'path').spec.usermeta.mcbench.series;
    assert.ok(series.odometry > 100 && series.reference > 100 && series.beacons === 16,
              `the path draws odometry, reference and beacons (${JSON.stringify(series)})`);
    const cmp = await server.api(`/v1/compare?baseline=${finished.categorical}&current=${finished.categorical}`);
    assert.deepEqual([...await checkPlots('compare', cmp.plots)], ['paired']);
  });

  test('the HTML of mcbench report renders all its plots in Chromium offline', async () => {
    const dir = tempDir('mcb-report-');
    const resultPath = path.join(dir, 'result.json');
    const reportPath = path.join(dir, 'report.html');
    const result = await fetchAgainOnClosed(`${server.url}/v1/jobs/${finished.grid}/result`).then((r) => r.text());
    fs.writeFileSync(resultPath, result);
    execFileSync(mcbench, ['report', resultPath, '-o', reportPath], {stdio: ['ignore', 'ignore', 'inherit']});
    const {plots} = await server.api(`/v1/jobs/${finished.grid}/plots`);

    const browser = await launchChromium();
    try {
      const context = await browser.newContext({viewport: {width: 1280, height: 800}, offline: true});
      const page = await context.newPage();
      const problems = [];
      page.on('console', (m) => { if (m.type() === 'error') problems.push(m.text()); });
      page.on('pageerror', (e) => problems.push(e.message));
      // Only the file itself may load: anything else (a CDN, the server) is refused and named.
      await context.route(/.*/, (route) => {
        if (route.request().url().startsWith('file:')) return route.continue();
        problems.push(`report requested ${route.request().url()}`);
        return route.abort();
      });
      await page.goto(`file://${reportPath}`);
      await page.waitForFunction((n) => document.querySelectorAll('figure.plot svg.marks').length >= n,
                                 plots.length, {timeout: 60000});
      // Vega's SVG renderer draws the "primary" layer as <g class="... primary_marks"> with one
      // element per item (one path per series for a line).
      const figs = await page.$$eval('figure.plot', (fs) => fs.map((f) => ({
        name: f.id.replace(/^plot-/, ''), marks: Number(f.dataset.marks),
        width: f.querySelector('svg.marks')?.getBoundingClientRect().width || 0,
        drawn: [...f.querySelectorAll('svg.marks g.primary_marks')].reduce((n, g) => n + g.children.length, 0),
        line: f.querySelector('svg.marks g.primary_marks')?.classList.contains('mark-line') || false})));
      assert.deepEqual(figs.map((f) => [f.name, f.marks]), plots.map((p) => [p.name, p.marks]),
                       'the report holds every plot of the job with its marks');
      for (const f of figs) {
        assert.ok(f.width > 100, `report plot ${f.name} is drawn (${f.width}px)`);
        if (f.line) assert.ok(f.drawn > 0, `report plot ${f.name}: its line is drawn`);
        else assert.equal(f.drawn, f.marks, `report plot ${f.name}: ${f.drawn} marks drawn, ${f.marks} announced`);
      }
      await page.screenshot({path: path.join(screenshotDir(), 'report-1280.png'), fullPage: true});
      assert.deepEqual(problems, []);
    } finally {
      await browser.close();
    }
  });
});
