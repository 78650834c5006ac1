// mcbench dashboard: view_job.js (in progress)
