// mcbench dashboard: view_jobs.js (in progress)
