// In-page navigation: views call go(href); app.js routes on the 'mcb:navigate' event.
export function go(href, {replace = false} = {}) {
  if (replace) history.replaceState(null, '', href); else history.pushState(null, '', href);
  window.dispatchEvent(new Event('mcb:navigate'));
}

// Polls `fn` every `ms` until it returns false or stop() is called; returns stop.
export function poll(fn, ms) {
  let timer = null, stopped = false;
  const tick = async () => {
    if (stopped) return;
    let again = true;
    try { again = (await fn()) !== false; } catch (err) { console.error(err); }
    if (!stopped && again) timer = setTimeout(tick, ms);
  };
  timer = setTimeout(tick, ms);
  return () => { stopped = true; clearTimeout(timer); };
}
