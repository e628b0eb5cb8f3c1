# default (CPU, 2 cores): the base (params/04_one_shot_dml.yaml) is this profile; its header lists
# the deviations from the thesis and the measured times (over an hour in one run: staged).
profile: default
