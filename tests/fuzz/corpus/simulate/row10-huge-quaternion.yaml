initial_state: {quaternion: [1e308, 1e308, 0, 0]}
