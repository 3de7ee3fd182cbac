#set payload.mass=1
simulation: {duration: 1}
name: "café"
