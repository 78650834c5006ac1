// Submit: a job spec editor prefilled from the bundled examples (GET /v1/examples). A spec the
// server refuses shows its message at the field it names (error.field, a JSON pointer): the
// line is marked in the editor's gutter and selected, and the message sits under the editor.
import {api, enc} from './api.js';
import {h, fill, errorBox} from './dom.js';
import {go} from './nav.js';
import {locatePointer} from './json_locate.js';

export async function submitView(main, _params, query) {
  const examples = await api('/v1/examples');
  const wanted = query.get('example');
  const initial = examples.find((e) => e.name === wanted) ||
                  examples.find((e) => e.spec && e.spec.sweep) || examples[0];

  const picker = h('select', {id: 'example', name: 'example'},
                   examples.map((e) => h('option', {value: e.name, selected: e === initial},
                                         `${e.name}${e.spec && e.spec.sweep ? ' (sweep)' : ''}`)));
  const editor = h('textarea', {id: 'spec', name: 'spec', spellcheck: 'false', rows: 18,
                                autocomplete: 'off', 'aria-describedby': 'spec-help spec-error'});
  const gutter = h('pre', {class: 'gutter', 'aria-hidden': 'true'});
  const message = h('div', {id: 'spec-error', class: 'field-error', 'aria-live': 'assertive'});
  const submit = h('button', {type: 'submit', class: 'primary', id: 'submit-job'}, 'Submit job');

  const setSpec = (spec) => { editor.value = JSON.stringify(spec, null, 2); clearError(); };
  const lines = () => editor.value.split('\n').length;
  const drawGutter = (bad = 0) => {
    fill(gutter, Array.from({length: lines()}, (_, k) =>
      h('span', {class: k + 1 === bad ? 'bad' : null}, String(k + 1))).flatMap((s) => [s, '\n']));
    gutter.scrollTop = editor.scrollTop;
  };
  const clearError = () => {
    fill(message);
    editor.removeAttribute('aria-invalid');
    delete editor.dataset.errorField;
    drawGutter();
  };
  const showError = (err) => {
    const where = err.field ? locatePointer(editor.value, err.field) : null;
    editor.setAttribute('aria-invalid', 'true');
    editor.dataset.errorField = err.field || '';
    fill(message, h('p', {class: 'error', role: 'alert'},
      err.field ? h('code', {class: 'pointer'}, err.field) : null,
      err.field ? ' ' : null,
      where ? h('span', {class: 'where'}, `(line ${where.line}${where.found ? '' : ', the enclosing object'}) `) : null,
      err.message));
    if (where) {
      drawGutter(where.line);
      editor.focus();
      editor.setSelectionRange(where.start, where.end);
      // Scroll the marked line into view (about one line height per line).
      const lh = parseFloat(getComputedStyle(editor).lineHeight) || 18;
      editor.scrollTop = Math.max(0, (where.line - 3) * lh);
      gutter.scrollTop = editor.scrollTop;
    } else {
      drawGutter();
    }
  };

  picker.addEventListener('change', () => {
    setSpec(examples.find((e) => e.name === picker.value).spec);
    history.replaceState(null, '', `/submit?example=${enc(picker.value)}`);
  });
  editor.addEventListener('input', () => drawGutter());
  editor.addEventListener('scroll', () => { gutter.scrollTop = editor.scrollTop; });

  const form = h('form', {id: 'submit-form', novalidate: true},
    h('div', {class: 'toolbar'}, h('label', {for: 'example'}, 'Start from example'), picker),
    h('label', {for: 'spec'}, 'Job spec (JSON)'),
    h('p', {id: 'spec-help', class: 'help'},
      'A job spec as README "Job spec" describes it; the server checks it before anything runs.'),
    h('div', {class: 'editor'}, gutter, editor),
    message,
    h('div', {class: 'actions'}, submit));
  form.addEventListener('submit', async (e) => {
    e.preventDefault();
    clearError();
    submit.disabled = true;
    try {
      const job = await api('/v1/jobs', {method: 'POST', body: editor.value});
      go(`/jobs/${enc(job.id)}`);
    } catch (err) {
      showError(err);
    } finally {
      submit.disabled = false;
    }
  });
  fill(main, h('h1', {}, 'Submit a job'), form);
  setSpec(initial ? initial.spec : {version: 1});
}
