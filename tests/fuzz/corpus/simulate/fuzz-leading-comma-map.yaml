,  payload: {mass:1,  {x: 1}: !}
