payload: {mass: 1e40}
