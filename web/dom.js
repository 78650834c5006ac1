// mcbench dashboard: dom.js (in progress)
