profile: thesis
synthetic_scale: 1.0
