// The dashboard's controls in headless Chromium against a real `mcbench serve`: a bad spec
// shows the server's error at the field it names; the token flow of a service started with
// --token; the jobs list's status filter, page tokens, live progress and cancel.
import {describe, test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import {startServer, launchChromium, example} from './support.mjs';
import {watch, screenshot} from './page_checks.mjs';

let server, browser, secured;
const small = {...example('rail-ekf'), trials: 1};
const pageJobs = [];  // three small jobs for the list's filter and pages, newest last
let securedJob;
before(async () => {
  [server, browser, secured] = await Promise.all([startServer(), launchChromium(),
                                                  startServer(['--token', 's3cret-token'])]);
  // Submitted now, so that they run while the first test works on the Submit page.
  for (const name of ['page-a', 'page-b', 'page-c'])
    pageJobs.push((await server.api('/v1/jobs', {method: 'POST', body: {...small, name}})).id);
  securedJob = (await secured.api('/v1/jobs', {method: 'POST', body: small})).id;
});
after(async () => {
  await browser?.close();
  await Promise.all([server?.stop(), secured?.stop()]);
});

const isSubmit = (r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/v1/jobs';

// The three are independent (the first submits nothing that is accepted, the last has its own
// service): they run at once.
describe('the controls', {concurrency: true}, () => {
  test('a spec the server refuses shows its message at the field it names', async () => {
    const page = await browser.newPage({viewport: {width: 1280, height: 800}});
    const w = watch(page, {allowStatus: (r) => isSubmit(r) && r.status() === 422});
    await w.goto(`${server.url}/submit`);
    await page.selectOption('#example', 'rail-ekf');
    const spec = JSON.parse(await page.inputValue('#spec'));
    const bad = {...spec, filter: {...spec.filter, sensors: ['sonar1', 'no-such-sensor']}};
    // What the server says about it, asked directly.
    const direct = await server.api('/v1/jobs', {method: 'POST', body: bad}).catch((e) => e);
    assert.equal(direct.status, 422);
    const error = JSON.parse(direct.text).error;
    assert.match(error.field, /^\/filter\/sensors/, 'the server names the field');
    const text = JSON.stringify(bad, null, 2);
    await page.fill('#spec', text);
    await page.click('#submit-job');
    await page.waitForSelector('#spec-error .error');
    assert.equal(await page.textContent('#spec-error code.pointer'), error.field);
    assert.match(await page.textContent('#spec-error'), new RegExp(error.message.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')));
    assert.equal(await page.getAttribute('#spec', 'aria-invalid'), 'true');
    // The gutter marks the line of the field, and the editor selects it.
    const line = text.split('\n').findIndex((l) => l.includes('no-such-sensor')) + 1;
    assert.equal(await page.textContent('.gutter .bad'), String(line));
    const selected = await page.$eval('#spec', (t) => t.value.slice(t.selectionStart, t.selectionEnd));
    assert.equal(selected, '"no-such-sensor"');
    assert.equal(new URL(page.url()).pathname, '/submit', 'nothing was submitted');
    await screenshot(page, 'submit-error-1280');
    w.assertClean();
    await page.close();
  });

  test('the jobs list filters by status, pages by the API\'s tokens, shows live progress and cancels', async () => {
    const done = [];
    for (const id of pageJobs) done.push((await server.waitFinished(id)).id);
    // A long job to watch and cancel (its trials take long enough to be seen running).
    const {id: long} = await server.api('/v1/jobs', {method: 'POST',
                                                     body: {...example('demo'), name: 'long-one', trials: 100000}});
    const page = await browser.newPage({viewport: {width: 1280, height: 800}});
    const w = watch(page);
    await w.goto(`${server.url}/`);
    const row = `tr[data-job="${long}"]`;
    await page.waitForSelector(`${row}[data-status="running"]`, {timeout: 60000});
    const before = await page.$eval(`${row} progress`, (p) => p.value);
    await page.waitForFunction(([sel, v]) => document.querySelector(sel)?.value > v, [`${row} progress`, before],
                               {timeout: 60000});
    await screenshot(page, 'jobs-running-1280');
    await page.click(`${row} button:has-text("Cancel")`);
    await page.waitForSelector(`${row}[data-status="cancelled"]`, {timeout: 30000});
    assert.equal((await server.api(`/v1/jobs/${long}`)).status, 'cancelled');

    // Status filter: only cancelled jobs, then only succeeded ones; the filter is in the address.
    await page.selectOption('#status-filter', 'cancelled');
    await page.waitForURL(/\?status=cancelled$/);
    await page.waitForFunction(() => document.querySelectorAll('#jobs-list tbody tr').length === 1);
    assert.deepEqual(await page.$$eval('#jobs-list tbody tr', (t) => t.map((r) => r.dataset.job)), [long]);
    await page.selectOption('#status-filter', 'succeeded');
    await page.waitForURL(/\?status=succeeded$/);
    await page.waitForFunction(() => document.querySelectorAll('#jobs-list tbody tr').length === 3);

    // Page tokens: one job a page, newest first, Older until the last, then Newest again.
    await w.goto(`${server.url}/?status=succeeded&page_size=1`);
    const seen = [];
    for (;;) {
      await page.waitForSelector('#jobs-list tbody tr');
      seen.push(...await page.$$eval('#jobs-list tbody tr', (t) => t.map((r) => r.dataset.job)));
      const older = await page.$('a[rel="next"]');
      if (!older) break;
      const url = page.url();
      await older.click();
      await page.waitForFunction((u) => location.href !== u, url);
      assert.match(page.url(), /page_token=/);
    }
    assert.deepEqual(seen, [...done].reverse(), 'every succeeded job once, newest first');
    await page.click('text=← Newest');
    await page.waitForFunction(() => !location.search.includes('page_token'));
    w.assertClean();
    await page.close();
  });

  test('with --token the page asks for the token, keeps it for the session and sends it', async () => {
    const id = securedJob;
    await secured.waitFinished(id);
    const context = await browser.newContext({viewport: {width: 1280, height: 800}});
    const page = await context.newPage();
    const w = watch(page, {allowStatus: (r) => r.status() === 401 && new URL(r.url()).pathname.startsWith('/v1/')});
    await w.goto(`${secured.url}/`);
    await page.waitForSelector('#token-dialog[open]');
    assert.equal(await page.$('#jobs-list tbody tr'), null, 'nothing is shown without the token');
    await screenshot(page, 'token-1280');
    // A wrong token is refused and asked for again.
    await page.fill('#token-input', 'wrong');
    await page.keyboard.press('Enter');
    await page.waitForSelector('#token-dialog[open] >> text=did not accept');
    await page.fill('#token-input', 's3cret-token');
    await page.keyboard.press('Enter');
    await page.waitForSelector(`tr[data-job="${id}"]`);
    assert.equal(await page.evaluate(() => sessionStorage.getItem('mcbench.token')), 's3cret-token');
    // A reload and another view use the kept token without asking.
    await w.reload();
    await page.waitForSelector(`tr[data-job="${id}"]`);
    await w.goto(`${secured.url}/jobs/${id}`);
    await page.waitForSelector('#job-plots[data-rendered="true"]', {timeout: 60000});
    assert.equal(await page.$('#token-dialog'), null);
    w.assertClean();
    await context.close();
  });
});
