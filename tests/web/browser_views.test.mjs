// The dashboard in headless Chromium against a real `mcbench serve`: a bundled sweep submitted
// through the Submit page, watched to the end on the Job page, every plot checked for its
// marks through the page's plot filter (also opened from its address), one trial, a planar
// trial's path (every series counted) and a comparison opened; every view loaded from its own
// address, at 1280x800 and at phone width, with screenshots; no console errors and no failed
// requests.
import {describe, test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import {startServer, launchChromium, example, fetchAgainOnClosed} from './support.mjs';
import {watch, assertPlots, screenshot, assertNoSideScroll, assertKeyboardAndLabels} from './page_checks.mjs';

// scenarios/jobs/demo.json: the demo sweep, a 4 x 2 grid. The page submits it cut to a few
// trials a point: the same points and plots (every kind a 2-D grid makes), a fraction of the work.
const kSweep = 'demo';
const kTrials = 6;
let server, browser;
const jobs = {};  // first (through the page), second (to compare with), planar (a path to draw), mapping (a built map)
const small = (spec) => ({...spec, trials: kTrials});

before(async () => {
  [server, browser] = await Promise.all([startServer(), launchChromium()]);
  // Through the API, so that they run while the page submits the first: the second job of the
  // comparison (the demo with two sensors) and a planar trial (the recorded lab loop, an EKF).
  const post = (body) => server.api('/v1/jobs', {method: 'POST', body}).then((j) => j.id);
  [jobs.second, jobs.planar, jobs.mapping] = await Promise.all([
    post({...small(example(kSweep)), name: 'demo-two-sensors', filter: {...example(kSweep).filter, sensors: ['sonar1', 'ir3']}}),
    post({version: 1, name: 'lab-ekf-trace', scenario: 'lab-recorded', trials: 1, seed: 1, filter: {type: 'ekf'}}),
    post({version: 1, name: 'lab-mapping-trace', trials: 1, seed: 1, filter: {type: 'grid-mapping', pose_source: 'odometry'},
          scenario: {robot: 'planar', source: {type: 'simulated', path: 'enmt482/planar/data.csv',
                     beacons: 'enmt482/planar/beacon_map.csv', map: 'enmt482/lab-map/map.yaml', laser: {beams: 45}}}})]);
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

// The Job page's plot filter (web/plot_filter.js): a plot shows when its kind is chosen and it
// has no metric or a chosen one.
const filtered = (plots, metrics, kinds) =>
  plots.filter((p) => (!kinds || kinds.includes(p.kind)) && (!p.metric || metrics.includes(p.metric)));

test('a sweep submitted through the page shows its summary, timing, every plot with its marks (through the filter), and a trial', async () => {
  const context = await browser.newContext({viewport: {width: 1280, height: 800}});
  const page = await context.newPage();
  const w = watch(page);
  await w.goto(`${server.url}/submit`);
  await page.selectOption('#example', kSweep);
  const text = await page.inputValue('#spec');
  assert.deepEqual(JSON.parse(text), example(kSweep), 'the editor holds the bundled example');
  await page.fill('#spec', JSON.stringify(small(JSON.parse(text)), null, 2));
  await page.click('#submit-job');
  await page.waitForURL(/\/jobs\/[^/]+$/);
  jobs.first = decodeURIComponent(new URL(page.url()).pathname.split('/').pop());
  await page.waitForSelector('#job-plots[data-rendered="true"]', {timeout: 180000});
  const job = await server.api(`/v1/jobs/${jobs.first}`);
  assert.equal(job.status, 'succeeded');
  const listed = (await server.api(`/v1/jobs/${jobs.first}/plots`)).plots;
  const metrics = [...new Set(listed.map((p) => p.metric).filter(Boolean))];
  assert.ok(metrics.length > 5 && listed.length > 30, `the demo sweep has many plots (${listed.length})`);

  // By default: position_rmse's plots and the timing, every other metric one click away.
  const defaults = filtered(listed, ['position_rmse']);
  assert.ok(defaults.some((p) => p.kind === 'timing') && defaults.length < listed.length / 3);
  await assertPlots(page, '#job-plots', defaults);
  assert.match(await page.textContent('#plot-filter-count'), new RegExp(`Showing ${defaults.length} of ${listed.length} plots`));
  assert.ok(await page.isChecked('#show-metrics-position_rmse') && !await page.isChecked('#show-metrics-nees_mean'));
  await screenshot(page, 'job-1280');
  // All metrics: every plot, each with its marks; the address says so.
  await page.click('#metrics-all');
  await page.waitForURL(/\?metrics=all$/);
  await assertPlots(page, '#job-plots', listed);
  // Leave out a kind: one click, in the address too.
  await page.click('#show-kinds-distribution');
  await page.waitForURL(/\?metrics=all&kinds=/);
  assert.ok(!new URL(page.url()).searchParams.get('kinds').split(',').includes('distribution'));
  await assertPlots(page, '#job-plots', listed.filter((p) => p.kind !== 'distribution'));
  await page.click('#metrics-default');
  await page.waitForURL((u) => u.search === '');
  await assertPlots(page, '#job-plots', defaults);
  // Back in the history: the previous filter again.
  await page.goBack();
  await page.waitForURL(/kinds=/);
  await assertPlots(page, '#job-plots', listed.filter((p) => p.kind !== 'distribution'));

  // The summary: one row per metric of every point, with its interval and the metric's unit.
  const result = await server.api(`/v1/jobs/${jobs.first}/result`);
  const units = new Map((await (await fetchAgainOnClosed(`${server.url}/static/metrics.json`)).json()).map((m) => [m.name, m.unit]));
  const rows = await page.$$eval('#summary .point', (pts) => pts.map((p) => ({
    point: Number(p.dataset.point),
    rows: [...p.querySelectorAll('tbody tr')].map((tr) => [...tr.children].map((c) => c.textContent))})));
  assert.equal(rows.length, result.points.length);
  for (const pt of result.points) {
    const shown = rows.find((r) => r.point === pt.index).rows;
    assert.deepEqual(shown.map((r) => r[0]), Object.keys(pt.metrics), `point ${pt.index}: every metric`);
    for (const r of shown) {
      assert.match(r[2], /^-?[\d.e+-]+ … -?[\d.e+-]+$/, `${r[0]}: an interval`);
      assert.equal(r[8], units.get(r[0]) ?? '', `${r[0]}: its unit`);
    }
  }
  assert.ok(units.get('position_rmse') === 'm', 'metrics.json gives units');
  const timingRows = await page.$$eval('#timing tbody tr', (trs) => trs.length);
  assert.equal(timingRows, result.points.length, 'timing per point');

  // One trial, opened from the Job page. A sweep of 8 points starts with its points folded:
  // open point 1, then its trial 2.
  await page.click(`.point[data-point="1"] > summary`);
  await page.click(`.point[data-point="1"] .trial-links a >> text="2"`);
  await page.waitForURL(/\/points\/1\/trials\/2$/);
  const trace = await server.api(`/v1/jobs/${jobs.first}/trace/plots?point=1&trial=2`);
  const shown = await assertPlots(page, '#trial-plots', trace.plots);
  assert.ok(shown.some((p) => p.kind === 'error') && shown.some((p) => p.kind === 'nees'), 'error and NEES over time');
  assert.ok(await page.$$eval('table.trial-metrics tbody tr', (r) => r.length) > 0, 'the trial\'s metrics');
  await screenshot(page, 'trial-1280');
  w.assertClean();
  await context.close();
});

// Then, at once (each reads what the first test made):
describe('the first job filtered from its address, a planar trial and a comparison', {concurrency: true}, () => {
  test('a filtered Job page opens from its address', async () => {
    const page = await browser.newPage({viewport: {width: 1280, height: 800}});
    const w = watch(page);
    const listed = (await server.api(`/v1/jobs/${jobs.first}/plots`)).plots;
    await w.goto(`${server.url}/jobs/${jobs.first}?metrics=nees_mean,lost&kinds=band,timing`);
    const expected = filtered(listed, ['nees_mean', 'lost'], ['band', 'timing']);
    assert.deepEqual([...new Set(expected.map((p) => p.kind))].sort(), ['band', 'timing']);
    await assertPlots(page, '#job-plots', expected);
    for (const [box, on] of [['metrics-nees_mean', true], ['metrics-lost', true], ['metrics-position_rmse', false],
                             ['kinds-band', true], ['kinds-forest', false]])
      assert.equal(await page.isChecked(`#show-${box}`), on, box);
    w.assertClean();
    await page.close();
  });

  test('a grid-mapping trial shows its built map as a heat map, each cell shaded by its probability', async () => {
    assert.equal((await server.waitFinished(jobs.mapping)).status, 'succeeded');
    const page = await browser.newPage({viewport: {width: 1280, height: 800}});
    const w = watch(page);
    await w.goto(`${server.url}/jobs/${jobs.mapping}/points/0/trials/0`);
    const {plots} = await server.api(`/v1/jobs/${jobs.mapping}/trace/plots?point=0&trial=0`);
    const map = plots.find((p) => p.kind === 'map');
    assert.ok(map, 'a grid-mapping trace has the map');
    const cells = map.spec.layer[0].data.values;
    assert.equal(map.marks, cells.length);
    // Odometry alone: walls seen (p > 0.65), free space cleared (p < 0.196), and cells between.
    assert.ok(cells.filter((c) => c.p > 0.65).length > 20, 'occupied blocks');
    assert.ok(cells.filter((c) => c.p < 0.196).length > 200, 'free blocks');
    await assertPlots(page, '#trial-plots', plots);  // one rect drawn per block
    // Every drawn cell: its datum, its place (k x k cells of the map's resolution) and its shade.
    const drawn = await page.$eval('#trial-plots figure[data-plot="map"]', (f) => {
      const out = [];
      (function walk(node) {
        if (!node) return;
        if (node.marktype === 'rect' && node.name === 'primary_marks')
          for (const it of node.items) out.push({p: it.datum.p, x: it.datum.x, width: it.width, height: it.height, fill: it.fill});
        for (const item of node.items || []) walk(item);
      })(f.mcbView.scenegraph().root);
      return out;
    });
    assert.equal(drawn.length, cells.length);
    assert.deepEqual(drawn.map((d) => d.p), cells.map((c) => c.p), 'one rect per block, in the data order');
    const grey = (fill) => {
      const m = /^#([0-9a-f]{2})([0-9a-f]{2})([0-9a-f]{2})$/i.exec(fill) || /^rgb\((\d+), ?(\d+), ?(\d+)\)$/.exec(fill);
      assert.ok(m, `a colour: ${fill}`);
      const [r, g, b] = m.slice(1, 4).map((v) => (v.length === 2 && /[a-f]/i.test(v)) || fill.startsWith('#') ? parseInt(v, 16) : Number(v));
      return 0.299 * r + 0.587 * g + 0.114 * b;
    };
    // The greys scheme over [0, 1]: the more likely occupied, the darker; equal blocks, equal size.
    const byP = [...drawn].sort((a, b) => a.p - b.p);
    for (let i = 1; i < byP.length; ++i)
      assert.ok(grey(byP[i].fill) <= grey(byP[i - 1].fill) + 1e-9, `p ${byP[i].p} is not darker than p ${byP[i - 1].p}`);
    assert.ok(grey(byP[0].fill) - grey(byP[byP.length - 1].fill) > 150, 'free is light, occupied dark');
    const k = map.spec.usermeta.mcbench.block_cells;
    assert.ok(k >= 1);
    const full = drawn.filter((d) => Math.abs(d.width - drawn[0].width) < 1e-6);
    assert.ok(full.length > 0.9 * drawn.length, 'blocks have one size (but at the map\'s edge)');
    await screenshot(page, 'trial-map-1280');
    w.assertClean();
    await page.close();
  });

  test('a planar trial draws reference, estimate, odometry and beacons over the lab map', async () => {
    assert.equal((await server.waitFinished(jobs.planar)).status, 'succeeded');
    const page = await browser.newPage({viewport: {width: 1280, height: 800}});
    const w = watch(page);
    await w.goto(`${server.url}/jobs/${jobs.planar}/points/0/trials/0`);
    const {plots} = await server.api(`/v1/jobs/${jobs.planar}/trace/plots?point=0&trial=0`);
    const path = plots.find((p) => p.kind === 'path');
    assert.ok(path, 'a planar trace has the path');
    // The server's counts against the trace itself: one odometry vertex per step with odometry.
    const trace = await server.api(`/v1/jobs/${jobs.planar}/trace?point=0&trial=0`);
    const [ox, oy] = ['odom_x_m', 'odom_y_m'].map((c) => trace.columns.indexOf(c));
    assert.ok(ox > 0 && oy > 0, 'the trace has the odometry columns');
    const withOdometry = trace.rows.filter((r) => r[ox] !== null && r[oy] !== null).length;
    assert.ok(withOdometry > 100);
    assert.deepEqual(path.spec.usermeta.mcbench.series, {reference: path.spec.usermeta.mcbench.series.reference,
                                                          odometry: withOdometry, beacons: 16});
    await assertPlots(page, '#trial-plots', plots);  // counts every layer of the path in the page
    await screenshot(page, 'trial-planar-1280');
    w.assertClean();
    await page.close();
  });

  test('a second job compared with the first shows the verdict table and the paired plot', async () => {
    const context = await browser.newContext({viewport: {width: 1280, height: 800}});
    const page = await context.newPage();
    const w = watch(page);
    assert.equal((await server.waitFinished(jobs.second)).status, 'succeeded');
    await w.goto(`${server.url}/jobs/${jobs.second}`);
    // From the second job's page, against the first as the baseline.
    await page.waitForSelector(`#compare-with option[value="${jobs.first}"]`, {state: 'attached'});
    await page.selectOption('#compare-with', jobs.first);
    await page.click('#compare-form button[type="submit"]');
    await page.waitForURL(/\/compare\?/);
    const q = new URL(page.url()).searchParams;
    assert.deepEqual([q.get('baseline'), q.get('current')], [jobs.first, jobs.second]);
    const report = await server.api(`/v1/compare?baseline=${jobs.first}&current=${jobs.second}`);
    await assertPlots(page, '#compare-plots', report.plots);
    const verdicts = await page.$$eval('table.verdicts tbody tr', (trs) => trs.map((tr) => tr.dataset.verdict));
    assert.deepEqual(verdicts, report.rows.map((r) => r.verdict), 'one row per gate verdict');
    assert.match(await page.textContent('#overall-verdict'), new RegExp(`Verdict: ${report.verdict}`));
    await screenshot(page, 'compare-1280');
    w.assertClean();
    await context.close();
  });
});

// Every view from its own address (a reload or a bookmark), at both sizes at once, with
// screenshots.
test('every view loads from its own address, fits, labels its controls, and Tab reaches them', {concurrency: true}, async (t) => {
  const sizes = [['1280', {width: 1280, height: 800}], ['phone', {width: 390, height: 844}]];
  await Promise.all(sizes.map(([label, viewport]) => t.test(`at ${viewport.width}x${viewport.height}`, async () => {
    const context = await browser.newContext({viewport, isMobile: label === 'phone', hasTouch: label === 'phone'});
    const page = await context.newPage();
    const w = watch(page);
    const views = [
      ['jobs', '/', async () => {
        await page.waitForSelector(`tr[data-job="${jobs.second}"]`);
        const bar = await page.$eval(`tr[data-job="${jobs.first}"] progress`, (p) => [p.value, p.max]);
        assert.equal(bar[0], bar[1], 'a finished job has a full progress bar');
      }],
      ['submit', '/submit', () => page.waitForSelector('#spec')],
      ['job', `/jobs/${jobs.first}`, async () => {
        await assertPlots(page, '#job-plots', filtered((await server.api(`/v1/jobs/${jobs.first}/plots`)).plots,
                                                       ['position_rmse']));
      }],
      ['trial', `/jobs/${jobs.first}/points/0/trials/0`, async () => {
        await assertPlots(page, '#trial-plots',
                          (await server.api(`/v1/jobs/${jobs.first}/trace/plots?point=0&trial=0`)).plots);
      }],
      ['compare', `/compare?baseline=${jobs.first}&current=${jobs.second}`, async () => {
        await assertPlots(page, '#compare-plots',
                          (await server.api(`/v1/compare?baseline=${jobs.first}&current=${jobs.second}`)).plots);
      }],
    ];
    for (const [name, address, check] of views) {
      await w.goto(server.url + address);  // as a reload or a bookmark would
      await check();
      await assertNoSideScroll(page, name);
      await screenshot(page, `${name}-${label}`);
      // Tab through every control at desktop size (a phone has no Tab key).
      await assertKeyboardAndLabels(page, name, {tab: label === '1280'});
    }
    w.assertClean();
    await context.close();
  })));
});
