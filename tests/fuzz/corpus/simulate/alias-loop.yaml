payload: &a {mass: *a}
