// The metric table (name, unit, better direction, doc) as `mcbench metrics --json` prints it,
// written beside the pages at build time (web/CMakeLists.txt), so units are not written twice.
let table = null;

export async function metricInfo() {
  if (!table) {
    table = fetch('/static/metrics.json').then((r) => {
      if (!r.ok) throw new Error(`/static/metrics.json: HTTP ${r.status} (build the mcb_web_metrics target)`);
      return r.json();
    }).then((list) => new Map(list.map((m) => [m.name, m])));
  }
  return table;
}
