bounds: {min: [0, 0], max: [65536, 65537]}
