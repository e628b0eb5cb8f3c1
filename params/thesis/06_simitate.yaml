# The thesis protocol: every basic motion, two robots (Panda for Sawyer unless sawyer_urdf is
# given), IK to convergence. CPU-bound (PyBullet); no GPU needed.
profile: thesis
sequences: null
robots: [tiago, panda]
ik_iterations: 100
ik_tolerance: 0.0001
place_seeds: 20
