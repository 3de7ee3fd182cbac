#set payload.mass=1e40
simulation: {duration: 1}
