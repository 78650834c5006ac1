// Checks run inside the page (playwright page.evaluate) and the problem log every browser test
// keeps: console errors, page errors, failed requests and HTTP errors, each named.
import assert from 'node:assert/strict';
import path from 'node:path';
import {screenshotDir} from './support.mjs';

// Records what went wrong on `page`. `allowStatus(response)` lets a test expect some HTTP
// errors (e.g. the 401 of the token flow).
export function watch(page, {allowStatus = () => false} = {}) {
  const problems = [];
  // A loaded machine (ctest -j2 beside other builds) can take long to load a page: waits are on
  // conditions, and a navigation may take as long as a plot does.
  page.setDefaultNavigationTimeout(120000);
  let navigating = false;
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    // Chromium logs every HTTP error answer as "Failed to load resource: ... status of N";
    // the 'response' handler below judges those, by URL and status.
    if (/^Failed to load resource: the server responded with a status of \d+/.test(m.text())) return;
    problems.push(`console error: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => {
    // A poll still in flight when the test itself loads another address is cut off by that.
    if (navigating && /ERR_ABORTED/.test(r.failure()?.errorText || '')) return;
    problems.push(`request failed: ${r.method()} ${r.url()} ${r.failure()?.errorText}`);
  });
  page.on('response', (r) => {
    if (r.status() < 400) return;
    if (allowStatus(r)) return;
    problems.push(`HTTP ${r.status()} for ${r.request().method()} ${r.url()}`);
  });
  return {
    problems,
    async goto(url) {
      navigating = true;
      try { await page.goto(url, {waitUntil: 'load'}); } finally { navigating = false; }
    },
    async reload() {
      navigating = true;
      try { await page.reload({waitUntil: 'load'}); } finally { navigating = false; }
    },
    assertClean() { assert.deepEqual(problems, [], problems.join('\n')); },
  };
}

// Every plot figure on the page: its name, the marks the server announced, and the marks the
// test counts itself in the figure's vega view (items of the scenegraph marks "primary_marks")
// and the SVG it drew.
// `layers`: further layer names whose items to count too (in `series`, by name).
export async function plotsOnPage(page, containerSelector, layers = []) {
  return page.$$eval(`${containerSelector} figure[data-plot]`, (figs, layers) => figs.map((f) => {
    const count = (name) => {
      if (!f.mcbView) return -1;
      let n = 0;
      (function walk(node) {
        if (!node) return;
        if (node.marktype && node.name === name) n += (node.items || []).length;
        for (const item of node.items || []) walk(item);
      })(f.mcbView.scenegraph().root);
      return n;
    };
    const marks = count('primary_marks');
    const series = Object.fromEntries(layers.map((l) => [l, count(`${l}_marks`)]));
    const svg = f.querySelector('.plot-body svg');
    // Vega's SVG renderer draws the layer as <g class="... primary_marks"> with one element
    // per item (one path per series for a line or an area).
    const groups = svg ? [...svg.querySelectorAll('g.primary_marks')] : [];
    const drawn = groups.reduce((n, g) => n + g.children.length, 0);
    const line = groups.some((g) => g.classList.contains('mark-line') || g.classList.contains('mark-area'));
    return {name: f.dataset.plot, kind: f.dataset.kind, expected: Number(f.dataset.expectedMarks), marks, drawn, line,
            svgPaths: svg ? svg.querySelectorAll('path, rect, line, image').length : 0,
            width: svg ? svg.getBoundingClientRect().width : 0, status: f.querySelector('.plot-status')?.textContent || '',
            series};
  }), layers);
}

// Asserts the page shows exactly the server's plots, each drawn with its announced marks; a
// plot whose spec the server gave inline with usermeta.mcbench.series (the path: reference,
// odometry, beacons) also drew that many items in each of those layers.
export async function assertPlots(page, containerSelector, serverPlots) {
  await page.waitForSelector(`${containerSelector}[data-rendered="true"]`, {timeout: 120000});
  const announcedSeries = new Map(serverPlots.map((p) => [p.name, p.spec?.usermeta?.mcbench?.series || {}]));
  const layers = [...new Set([...announcedSeries.values()].flatMap((s) => Object.keys(s)))];
  const shown = await plotsOnPage(page, containerSelector, layers);
  assert.deepEqual(shown.map((p) => p.name).sort(), serverPlots.map((p) => p.name).sort(), 'the page shows every plot');
  assert.ok(shown.length > 0, 'at least one plot');
  const announced = new Map(serverPlots.map((p) => [p.name, p.marks]));
  for (const p of shown) {
    assert.equal(p.status, '', `plot ${p.name}: ${p.status}`);
    assert.equal(p.expected, announced.get(p.name), `plot ${p.name}: the page announces the server's marks`);
    assert.ok(p.expected > 0, `plot ${p.name} has data marks`);
    assert.equal(p.marks, p.expected, `plot ${p.name} (${p.kind}) drew ${p.marks} marks, expected ${p.expected}`);
    if (p.line) assert.ok(p.drawn > 0, `plot ${p.name}: its line is in the SVG`);
    else assert.equal(p.drawn, p.expected, `plot ${p.name}: ${p.drawn} marks in the SVG, expected ${p.expected}`);
    assert.ok(p.svgPaths > 0 && p.width > 100, `plot ${p.name} drew an SVG (${p.svgPaths} elements, ${p.width}px)`);
    for (const [layer, n] of Object.entries(announcedSeries.get(p.name)))
      assert.equal(p.series[layer], n, `plot ${p.name}: layer ${layer} drew ${p.series[layer]} items, the server announced ${n}`);
  }
  return shown;
}

export async function screenshot(page, name) {
  await page.screenshot({path: path.join(screenshotDir(), `${name}.png`), fullPage: true});
}

// The page fits its width (wide tables and plots scroll inside their own boxes).
export async function assertNoSideScroll(page, what) {
  const {scroll, inner} = await page.evaluate(() => ({scroll: document.documentElement.scrollWidth,
                                                        inner: window.innerWidth}));
  assert.ok(scroll <= inner + 1, `${what}: the page is ${scroll}px wide in a ${inner}px window`);
}

// Every visible control (links, buttons, fields) has a name a screen reader reads out, and
// (with tab) the Tab key reaches each of them from the top of the page.
export async function assertKeyboardAndLabels(page, what, {tab = true} = {}) {
  const controls = await page.evaluate(() => {
    const sel = 'a[href], button, select, input, textarea, summary';
    const visible = (el) => { const r = el.getBoundingClientRect(); return r.width > 0 && r.height > 0 &&
                                getComputedStyle(el).visibility !== 'hidden'; };
    // Inside a folded <details> only its <summary> can take focus, until it is opened.
    const folded = (el) => { const d = el.closest('details:not([open])');
                             return d && !(el.tagName === 'SUMMARY' && el.parentElement === d); };
    return [...document.querySelectorAll(sel)].filter((el) => visible(el) && !folded(el) && !el.disabled &&
                                                          !el.closest('.skip') && el.tabIndex >= 0)
      .map((el, i) => {
        el.dataset.kb = String(i);
        const labelled = (el.labels && el.labels.length > 0 && [...el.labels].some((l) => l.textContent.trim())) ||
                         (el.getAttribute('aria-label') || '').trim() || (el.getAttribute('title') || '').trim() ||
                         (['A', 'BUTTON', 'SUMMARY'].includes(el.tagName) && el.textContent.trim());
        return {kb: String(i), tag: el.tagName.toLowerCase(), text: (el.textContent || el.id || '').trim().slice(0, 40),
                labelled: Boolean(labelled)};
      });
  });
  assert.ok(controls.length > 0, `${what}: has controls`);
  for (const c of controls) assert.ok(c.labelled, `${what}: ${c.tag} "${c.text}" has no label`);
  if (!tab) return;
  await page.evaluate(() => { document.activeElement?.blur(); window.scrollTo(0, 0); });
  await page.focus('body');
  const reached = new Set();
  for (let i = 0; i < controls.length + 15 && reached.size < controls.length; ++i) {
    await page.keyboard.press('Tab');
    const kb = await page.evaluate(() => document.activeElement?.dataset?.kb ?? null);
    if (kb !== null) reached.add(kb);
  }
  const missed = controls.filter((c) => !reached.has(c.kb)).map((c) => `${c.tag} "${c.text}"`);
  assert.deepEqual(missed, [], `${what}: Tab does not reach ${missed.join(', ')}`);
}
