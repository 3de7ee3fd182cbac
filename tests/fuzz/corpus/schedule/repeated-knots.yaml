type: knots
knots: [0, 0]
