# the thesis protocol: first sequence of each basic motion, two robots (Panda for Sawyer unless
profile: thesis
# sawyer_urdf is given), IK to convergence; CPU-bound (PyBullet), no GPU needed
sequences: null
robots: [tiago, panda]
ik_iterations: 100
ik_tolerance: 0.0001
place_seeds: 20
