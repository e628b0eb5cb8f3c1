# all five basic motions, TIAGo and Panda (Sawyer stand-in), IK to convergence
profile: default
sequences: null
robots: [tiago, panda]
ik_iterations: 50
ik_tolerance: 0.0001
place_seeds: 5
