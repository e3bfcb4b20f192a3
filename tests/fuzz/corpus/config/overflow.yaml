ground: {mode: fixed, camera_height_m: 1e400}
