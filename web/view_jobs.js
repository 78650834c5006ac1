// Jobs: the list, newest first, with status, a live progress bar, name, created, duration;
// a status filter and paging by the API's page tokens (both in the address); cancel.
import {api, enc} from './api.js';
import {h, fill, link, when, duration, statusBadge, progressBar, table, errorBox} from './dom.js';
import {go, poll} from './nav.js';

const kStatuses = ['queued', 'running', 'succeeded', 'failed', 'cancelled'];
const kPageSize = 20;

// The list's address; ?page_size= (1 to 100) overrides the default page size.
function listHref(status, pageSize, pageToken) {
  const q = new URLSearchParams();
  if (status) q.set('status', status);
  if (pageSize !== kPageSize) q.set('page_size', String(pageSize));
  if (pageToken) q.set('page_token', pageToken);
  const s = q.toString();
  return s ? `/?${s}` : '/';
}

export async function jobsView(main, _params, query) {
  const status = query.get('status') || '';
  const pageToken = query.get('page_token') || '';
  const asked = Number(query.get('page_size'));
  const pageSize = Number.isInteger(asked) && asked >= 1 && asked <= 100 ? asked : kPageSize;
  const select = h('select', {id: 'status-filter', name: 'status'},
                   h('option', {value: ''}, 'all'),
                   kStatuses.map((s) => h('option', {value: s, selected: s === status}, s)));
  select.addEventListener('change', () => go(listHref(select.value, pageSize, '')));
  const list = h('div', {id: 'jobs-list', 'aria-live': 'polite'});
  const pager = h('nav', {class: 'pager', 'aria-label': 'Pages'});
  fill(main,
    h('div', {class: 'title-row'},
      h('h1', {}, 'Jobs'),
      h('a', {href: '/submit', 'data-route': '', class: 'button primary'}, 'Submit a job')),
    h('div', {class: 'toolbar'},
      h('label', {for: 'status-filter'}, 'Status'), select),
    list, pager);

  const load = async () => {
    const q = new URLSearchParams({page_size: String(pageSize)});
    if (status) q.set('status', status);
    if (pageToken) q.set('page_token', pageToken);
    let page;
    try {
      page = await api(`/v1/jobs?${q}`);
    } catch (err) {
      fill(list, errorBox(`Could not list the jobs: ${err.message}`));
      return false;
    }
    render(list, page.jobs, load);
    fill(pager,
      pageToken ? link(listHref(status, pageSize, ''), '← Newest') : null,
      page.next_page_token ? h('a', {href: listHref(status, pageSize, page.next_page_token), 'data-route': '',
                                    rel: 'next'}, 'Older →') : null);
    return page.jobs.some((j) => j.status === 'queued' || j.status === 'running');
  };
  const live = await load();
  return live ? poll(load, 1000) : undefined;
}

function render(list, jobs, reload) {
  if (jobs.length === 0) {
    fill(list, h('p', {class: 'empty'}, 'No jobs here yet. ',
                 link('/submit', 'Submit one'), ' from a bundled example.'));
    return;
  }
  const rows = jobs.map((j) => {
    const active = j.status === 'queued' || j.status === 'running';
    const cancel = active ? h('button', {type: 'button', class: 'small', 'aria-label': `Cancel job ${j.name}`,
                                         onclick: async (e) => {
      e.target.disabled = true;
      try { await api(`/v1/jobs/${enc(j.id)}/cancel`, {method: 'POST'}); } catch (err) { alert(err.message); }
      reload();
    }}, 'Cancel') : null;
    return {attrs: {'data-job': j.id, 'data-status': j.status},
            cells: [link(`/jobs/${enc(j.id)}`, j.name || j.id), statusBadge(j.status),
                    progressBar(j, `Progress of ${j.name}`), when(j.created_at),
                    duration(j.started_at, j.finished_at), cancel]};
  });
  // Keep keyboard focus across a live refresh (the table is rebuilt every second).
  const focused = document.activeElement && list.contains(document.activeElement)
      ? document.activeElement.closest('tr')?.dataset.job : null;
  fill(list, table('Jobs, newest first', ['Name', 'Status', 'Progress', 'Created', 'Duration', 'Actions'], rows,
                   {class: 'jobs'}));
  if (focused) list.querySelector(`tr[data-job="${CSS.escape(focused)}"] a, tr[data-job="${CSS.escape(focused)}"] button`)?.focus();
}
