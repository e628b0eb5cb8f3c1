profile: default
synthetic_scale: 0.02
