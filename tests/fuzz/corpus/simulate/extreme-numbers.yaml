payload: {mass: .inf}
vehicle: {inertia: [1e-300, 1e300, -0.0]}
