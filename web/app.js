// mcbench dashboard: app.js (in progress)
