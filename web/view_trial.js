// mcbench dashboard: view_trial.js (in progress)
