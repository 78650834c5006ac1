// mcbench dashboard: plots.js (in progress)
