// mcbench dashboard: view_compare.js (in progress)
