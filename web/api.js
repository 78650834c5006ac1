// The service's /v1 API as the page uses it: JSON in and out, the bearer token from
// sessionStorage, and a token prompt on 401 (then the request is sent again).
import {h} from './dom.js';

const kTokenKey = 'mcbench.token';

export class ApiError extends Error {
  constructor(status, body) {
    const e = (body && body.error) || {};
    super(e.message || `HTTP ${status}`);
    this.status = status;
    this.code = e.code || 'http_' + status;
    this.field = e.field ?? null;
  }
}

let pendingPrompt = null;  // one prompt for all requests that got a 401 at the same time

// Asks for the token in a modal <dialog>; resolves once one is entered.
function askToken(message) {
  if (pendingPrompt) return pendingPrompt;
  pendingPrompt = new Promise((resolve) => {
    const input = h('input', {id: 'token-input', type: 'password', name: 'token', required: true,
                              autocomplete: 'current-password'});
    const dialog = h('dialog', {id: 'token-dialog', 'aria-labelledby': 'token-title'},
      h('form', {method: 'dialog'},
        h('h2', {id: 'token-title'}, 'Token required'),
        h('p', {}, message),
        h('label', {for: 'token-input'}, 'API token'),
        input,
        h('div', {class: 'actions'}, h('button', {type: 'submit', class: 'primary'}, 'Use token'))));
    dialog.addEventListener('cancel', (e) => e.preventDefault());  // a token is needed to go on
    dialog.addEventListener('close', () => {
      sessionStorage.setItem(kTokenKey, input.value.trim());
      dialog.remove();
      pendingPrompt = null;
      resolve();
    });
    document.body.append(dialog);
    dialog.showModal();
    input.focus();
  });
  return pendingPrompt;
}

// fetch() with the token; `as`: 'json' (default) or 'text'. Throws ApiError on a non-2xx answer.
export async function api(path, {method = 'GET', body, as = 'json'} = {}) {
  for (;;) {
    const headers = {};
    const token = sessionStorage.getItem(kTokenKey);
    if (token) headers.Authorization = `Bearer ${token}`;
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    const res = await fetch(path, {method, headers, body});
    if (res.status === 401) {
      await askToken(token ? 'The server did not accept that token. Enter the token the service was started with (--token).'
                           : 'This service needs a token (mcbench serve --token). Enter it to continue.');
      continue;
    }
    const text = await res.text();
    let data = text;
    if (as === 'json' || !res.ok) {
      try { data = text ? JSON.parse(text) : null; } catch { data = text; }
    }
    if (!res.ok) throw new ApiError(res.status, data);
    return data;
  }
}

export const enc = encodeURIComponent;
