// mcbench dashboard: view_submit.js (in progress)
