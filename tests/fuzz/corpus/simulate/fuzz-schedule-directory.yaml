controller:
  gain_schedule: .
