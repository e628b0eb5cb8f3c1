synthetic_scale: 0.02
