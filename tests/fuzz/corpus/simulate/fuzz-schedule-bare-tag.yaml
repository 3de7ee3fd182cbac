controller:
  gain_schedule: !paper
