payload: {mass: 1}
