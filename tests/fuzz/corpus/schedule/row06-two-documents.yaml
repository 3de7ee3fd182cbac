type: paper
---
type: knots
