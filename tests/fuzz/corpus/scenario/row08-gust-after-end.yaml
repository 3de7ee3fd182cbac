wind:
  gusts:
    - {start: 15, duration: 1, speed: [1, 0, 0]}
simulation: {duration: 10}
