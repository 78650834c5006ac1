// The dashboard in headless Chromium against a real `mcbench serve`: a bundled sweep submitted
// through the Submit page, watched to the end on the Job page, every plot checked for its
// marks through the page's plot filter (also opened from its address), one trial, a planar
// trial's path (every series counted) and a comparison opened; every view loaded from its own
// address, at 1280x800 and at phone width, with screenshots; no console errors and no failed
// requests.
import {describe, test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import {startServer, launchChromium, example} from './support.mjs';
import {watch, assertPlots, screenshot, assertNoSideScroll, assertKeyboardAndLabels} from './page_checks.mjs';

// scenarios/jobs/demo.json: the demo sweep, a 4 x 2 grid. The page submits it cut to a few
// trials a point: the same points and plots (every kind a 2-D grid makes), a fraction of the work.
const kSweep = 'demo';
const kTrials = 6;
let server, browser;
const jobs = {};  // first (through the page), second (to compare with), planar (a path to draw)
const small = (spec) => ({...spec, trials: kTrials});

before(async () => {
  [server, browser] = await Promise.all([startServer(), launchChromium()]);
  // Through the API, so that they run while the page submits the first: the second job of the
  // comparison (the demo with two sensors) and a planar trial (the recorded lab loop, an EKF).
  const post = (body) => server.api('/v1/jobs', {method: 'POST', body}).then((j) => j.id);
  [jobs.second, jobs.planar] = await Promise.all([
    post({...small(example(kSweep)), name: 'demo-two-sensors', filter: {...example(kSweep).filter, sensors: ['sonar1', 'ir3']}}),
    post({version: 1, name: 'lab-ekf-trace', scenario: 'lab-recorded', trials: 1, seed: 1, filter: {type: 'ekf'}})]);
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
  const units = new Map((await (await fetch(`${server.url}/static/metrics.json`)).json()).map((m) => [m.name, m.unit]));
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
