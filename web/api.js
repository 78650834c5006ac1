// mcbench dashboard: api.js (in progress)
