// Finds where a JSON pointer (RFC 6901, as the server's error.field) sits in JSON text, so the
// editor can mark the line of the field an error names. A pointer to a member that is not in
// the text (a required field left out) gives the deepest enclosing value that is.

// Returns {start, end, line, found} (character offsets, 1-based line) or null for text that
// does not parse.
export function locatePointer(text, pointer) {
  const want = pointer === '' || pointer === '/' ? [] :
      pointer.replace(/^\//, '').split('/').map((t) => t.replace(/~1/g, '/').replace(/~0/g, '~'));
  let i = 0;
  let best = null;  // deepest match so far: {depth, start, end}
  const ws = () => { while (i < text.length && ' \t\r\n'.includes(text[i])) ++i; };
  const fail = () => { throw new Error('bad json'); };
  const str = () => {
    const start = i++;
    while (i < text.length && text[i] !== '"') i += text[i] === '\\' ? 2 : 1;
    if (i >= text.length) fail();
    ++i;
    return JSON.parse(text.slice(start, i));
  };
  // Parses one value at i; `path` is its pointer tokens; `keyStart` where its member key began.
  const value = (path, keyStart) => {
    ws();
    const start = i;
    const onPath = path.length <= want.length && path.every((t, k) => t === want[k]);
    const c = text[i];
    if (c === '{' || c === '[') {
      ++i; ws();
      const close = c === '{' ? '}' : ']';
      let index = 0;
      while (text[i] !== close) {
        if (i >= text.length) fail();
        if (c === '{') {
          ws();
          if (text[i] !== '"') fail();
          const ks = i;
          const key = str();
          ws();
          if (text[i++] !== ':') fail();
          value([...path, key], ks);
        } else {
          value([...path, String(index++)], null);
        }
        ws();
        if (text[i] === ',') { ++i; ws(); } else if (text[i] !== close) fail();
      }
      ++i;
    } else if (c === '"') {
      str();
    } else {
      const m = /^-?\d+(\.\d+)?([eE][+-]?\d+)?|^(true|false|null)/.exec(text.slice(i));
      if (!m) fail();
      i += m[0].length;
    }
    if (onPath && (!best || path.length > best.depth)) {
      best = {depth: path.length, start: keyStart ?? start, end: i};
    }
  };
  try {
    value([], null);
  } catch {
    return null;
  }
  if (!best) return null;
  const line = text.slice(0, best.start).split('\n').length;
  return {start: best.start, end: best.end, line, found: best.depth === want.length};
}
