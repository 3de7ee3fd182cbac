#set name=café
payload: {mass: 0.5}
