// The dashboard in headless Chromium against a real `mcbench serve`: a bundled sweep submitted
// through the Submit page, watched to the end on the Job page, every plot checked for its
// marks, one trial and a comparison opened; every view loaded from its own address, at
// 1280x800 and at phone width, with screenshots; no console errors and no failed requests.
import {test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import {startServer, launchChromium, example} from './support.mjs';
import {watch, assertPlots, screenshot, assertNoSideScroll, assertKeyboardAndLabels} from './page_checks.mjs';

const kSweep = 'demo';  // scenarios/jobs/demo.json: the demo sweep, a 4 x 2 grid of 50 trials
let server, browser;
const jobs = {};  // first, second: ids

before(async () => {
  [server, browser] = await Promise.all([startServer(), launchChromium()]);
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

// Submits the example through the Submit page (optionally edited) and waits on its Job page.
async function submitThroughPage(page, w, edit) {
  await w.goto(`${server.url}/submit`);
  await page.selectOption('#example', kSweep);
  const text = await page.inputValue('#spec');
  assert.deepEqual(JSON.parse(text), example(kSweep), 'the editor holds the bundled example');
  if (edit) await page.fill('#spec', JSON.stringify(edit(JSON.parse(text)), null, 2));
  await page.click('#submit-job');
  await page.waitForURL(/\/jobs\/[^/]+$/);
  const id = decodeURIComponent(new URL(page.url()).pathname.split('/').pop());
  await page.waitForSelector('#job-plots[data-rendered="true"]', {timeout: 180000});
  return id;
}

test('a sweep submitted through the page shows its summary, timing, every plot with its marks, and a trial', async () => {
  const context = await browser.newContext({viewport: {width: 1280, height: 800}});
  const page = await context.newPage();
  const w = watch(page);
  jobs.first = await submitThroughPage(page, w);
  const job = await server.api(`/v1/jobs/${jobs.first}`);
  assert.equal(job.status, 'succeeded');
  const listed = await server.api(`/v1/jobs/${jobs.first}/plots`);
  await assertPlots(page, '#job-plots', listed.plots);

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
  await screenshot(page, 'job-1280');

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

test('a second job compared with the first shows the verdict table and the paired plot', async () => {
  const context = await browser.newContext({viewport: {width: 1280, height: 800}});
  const page = await context.newPage();
  const w = watch(page);
  jobs.second = await submitThroughPage(page, w, (spec) => ({...spec, name: 'demo-two-sensors',
                                                             filter: {...spec.filter, sensors: ['sonar1', 'ir3']}}));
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

// Every view from its own address (a reload or a bookmark), at both sizes, with screenshots.
for (const [label, viewport] of [['1280', {width: 1280, height: 800}], ['phone', {width: 390, height: 844}]]) {
  test(`every view loads from its own address at ${viewport.width}x${viewport.height}, fits, labels its controls${label === '1280' ? ', and Tab reaches them' : ''}`, async () => {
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
        await assertPlots(page, '#job-plots', (await server.api(`/v1/jobs/${jobs.first}/plots`)).plots);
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
      await assertKeyboardAndLabels(page, name, {tab: label === '1280'});
    }
    w.assertClean();
    await context.close();
  });
}
