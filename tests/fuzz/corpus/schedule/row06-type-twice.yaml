type: knots
type: paper
