simulation: {log_period: 1e-9}
