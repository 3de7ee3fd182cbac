payload: {mass: 0.5, mass: -1}
