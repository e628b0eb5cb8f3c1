profile: smoke
synthetic_scale: 0.005
