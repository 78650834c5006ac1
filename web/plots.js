// Renders the server's Vega-Lite specs with vega-embed (loaded as window.vegaEmbed from
// /static/vendor/), one <figure> per plot. The rendered view is kept on the figure
// (figure.mcbView) and its mark count in data-rendered-marks, so tests and users can check
// what was drawn against the "marks" the server announced.
import {h} from './dom.js';

// The items of every scenegraph mark named `name` (vega-lite names a unit's marks
// "<layer name>_marks"; a faceted or coloured layer has one such mark per group).
export function countMarks(view, name = 'primary_marks') {
  let n = 0;
  (function walk(node) {
    if (!node) return;
    if (node.marktype && node.name === name) n += (node.items || []).length;
    for (const item of node.items || []) walk(item);
  })(view.scenegraph().root);
  return n;
}

// A figure for one plot entry {name, title, kind, marks}; call render(spec) on it.
export function plotFigure(entry) {
  const body = h('div', {class: 'plot-body'});
  const status = h('p', {class: 'plot-status'}, 'Loading plot…');
  const fig = h('figure', {class: `plot plot-${entry.kind}`, id: `plot-${entry.name}`,
                           'data-plot': entry.name, 'data-kind': entry.kind,
                           'data-expected-marks': entry.marks},
                h('figcaption', {}, entry.title || entry.name), status, body);
  fig.render = async (spec) => {
    // The spec's own title is drawn in the plot; the caption then only names it for screen readers.
    if (spec.title) fig.querySelector('figcaption').classList.add('visually-hidden');
    // The figure's width decides the plot's; a narrow screen gets a narrow plot.
    // (autosize fit-x with contains: padding makes the axes and legend part of this width.)
    const width = Math.max(240, Math.min(body.clientWidth || 600, 1180) - 24);
    const sized = {...spec};
    const composite = ['facet', 'concat', 'hconcat', 'vconcat', 'repeat'].some((k) => k in spec);
    if (!composite) {
      if (typeof spec.width === 'number') {
        // A spec that fixes its size (e.g. a map's aspect ratio) keeps it, shrunk to fit.
        if (spec.width > width) {
          sized.width = width;
          if (typeof spec.height === 'number') sized.height = Math.round(spec.height * width / spec.width);
        }
      } else {
        sized.width = width;
        if (sized.autosize === undefined) sized.autosize = {type: 'fit-x', contains: 'padding'};
      }
    }
    try {
      const result = await window.vegaEmbed(body, sized, {
        renderer: 'svg', actions: {export: true, source: true, compiled: false, editor: false},
        ariaLabel: entry.title});
      fig.mcbView = result.view;
      // vega-embed's actions menu is a <summary> holding only an icon: give it a name.
      body.querySelector('details > summary')?.setAttribute('aria-label', `Save or view the source of ${entry.title || entry.name}`);
      fig.dataset.renderedMarks = String(countMarks(result.view));
      status.remove();
    } catch (err) {
      status.textContent = `This plot could not be drawn: ${err.message}`;
      status.classList.add('error');
      console.error(`plot ${entry.name}:`, err);
      fig.dataset.renderedMarks = 'error';
    }
  };
  return fig;
}

// Headings for the groups of plots, by kind (docs/dashboard-contract.md).
const kKindTitles = {
  band: 'Metric against a swept parameter, with the 95% band',
  errorbar: 'Metric per parameter value, with the 95% interval',
  heatmap: 'Heat maps of the grid',
  forest: 'Paired difference of every point to the reference point',
  tornado: 'One at a time: paired change from the center',
  morris: 'Morris screening: mu* against sigma',
  distribution: 'Per-trial values',
  timing: 'Timing per point',
  error: 'Position error over time',
  nees: 'NEES over time',
  path: 'Path over the lab map',
  map: 'The built map (occupancy probability)',
  paired: 'Current against baseline',
};

// Figures for entries that carry their spec inline ({..., spec}) or by href (fetched with
// `load(href)`), grouped by kind in the order the kinds first appear; resolves when all are
// drawn (container.dataset.rendered = 'true'). With a `cache` (a Map kept by the caller), a
// figure drawn once is reused when its entry is shown again (the Job page's plot filter), and
// only the latest call on a container marks it rendered.
export async function renderPlots(container, entries, load, cache = new Map()) {
  const generation = (container.mcbGeneration || 0) + 1;
  container.mcbGeneration = generation;
  container.dataset.rendered = 'false';
  const figs = entries.map((e) => {
    let fig = cache.get(e.name);
    if (!fig) {
      fig = plotFigure(e);
      cache.set(e.name, fig);
    }
    return fig;
  });
  const groups = new Map();
  entries.forEach((e, i) => {
    if (!groups.has(e.kind)) groups.set(e.kind, []);
    groups.get(e.kind).push(figs[i]);
  });
  // Headings only when they group something (a trial's plots are one of each kind).
  const headings = [...groups.values()].some((list) => list.length > 1);
  container.replaceChildren(...[...groups].map(([kind, list]) =>
    h('section', {class: 'plot-group', 'data-kind': kind, 'aria-label': kKindTitles[kind] || kind},
      headings ? h('h3', {}, kKindTitles[kind] || kind) : null,
      h('div', {class: 'plots'}, list))));
  container.dataset.plotCount = String(entries.length);
  await Promise.all(entries.map((e, i) => {
    const fig = figs[i];
    fig.drawn ||= (async () => {
      try {
        const spec = e.spec || await load(e.href);
        await fig.render(spec);
      } catch (err) {
        fig.querySelector('.plot-status').textContent = `This plot could not be loaded: ${err.message}`;
        fig.dataset.renderedMarks = 'error';
      }
    })();
    return fig.drawn;
  }));
  if (container.mcbGeneration === generation) container.dataset.rendered = 'true';
}

export {kKindTitles};
