// The dashboard's entry point: the header, and a router on location.pathname that mounts one
// view at a time. Every view has its own address, so a reload or a bookmark shows the same view.
import {h, fill} from './dom.js';
import {go} from './nav.js';
import {jobsView} from './view_jobs.js';
import {submitView} from './view_submit.js';
import {jobView} from './view_job.js';
import {trialView} from './view_trial.js';
import {compareView} from './view_compare.js';

// [pattern, view, title]; a view is async (main, params, query) => cleanup function or nothing.
const kRoutes = [
  [/^\/$/, jobsView, 'Jobs'],
  [/^\/submit$/, submitView, 'Submit a job'],
  [/^\/jobs\/([^/]+)$/, jobView, 'Job'],
  [/^\/jobs\/([^/]+)\/points\/(\d+)\/trials\/(\d+)$/, trialView, 'Trial'],
  [/^\/compare$/, compareView, 'Compare'],
];

let cleanup = null;

function header() {
  const nav = (href, text) => h('a', {href, 'data-route': '', 'data-nav': href}, text);
  return h('header', {class: 'top'},
    h('a', {href: '#main', class: 'skip'}, 'Skip to content'),
    h('a', {href: '/', 'data-route': '', class: 'brand'}, 'mcbench'),
    h('nav', {'aria-label': 'Main'}, nav('/', 'Jobs'), nav('/submit', 'Submit'), nav('/compare', 'Compare')));
}

async function route() {
  if (cleanup) { cleanup(); cleanup = null; }
  const main = document.getElementById('main');
  const path = location.pathname.replace(/\/+$/, '') || '/';
  const query = new URLSearchParams(location.search);
  for (const a of document.querySelectorAll('header nav a')) {
    const active = a.dataset.nav === '/' ? path === '/' : path.startsWith(a.dataset.nav);
    if (active) a.setAttribute('aria-current', 'page'); else a.removeAttribute('aria-current');
  }
  main.dataset.view = '';
  for (const [pattern, view, title] of kRoutes) {
    const m = path.match(pattern);
    if (!m) continue;
    document.title = `${title} · mcbench`;
    main.dataset.view = view.name;
    fill(main);
    try {
      cleanup = (await view(main, m.slice(1).map(decodeURIComponent), query)) || null;
    } catch (err) {
      fill(main, h('h1', {}, title), h('p', {class: 'error', role: 'alert'}, err.message));
      console.error(err);
    }
    return;
  }
  document.title = 'Not found · mcbench';
  fill(main, h('h1', {}, 'Not found'), h('p', {}, `There is no page at ${location.pathname}. `,
       h('a', {href: '/', 'data-route': ''}, 'See the jobs.')));
}

document.body.prepend(header());
document.addEventListener('click', (e) => {
  const a = e.target.closest('a[data-route]');
  if (!a || e.defaultPrevented || e.button !== 0 || e.metaKey || e.ctrlKey || e.shiftKey || e.altKey) return;
  e.preventDefault();
  go(a.getAttribute('href'));
  document.getElementById('main').focus({preventScroll: true});
});
window.addEventListener('popstate', route);
window.addEventListener('mcb:navigate', route);
route();
