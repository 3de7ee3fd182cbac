simulation: {duration: 1e9}
