payload: {mass: 0.5}
payload: {mass: 1}
