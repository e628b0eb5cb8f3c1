# default (CPU, 2 cores, under an hour in one run: the recipe search, then every table): the base
# (params/04_one_shot_dml.yaml) is this profile; its header lists the deviations from the thesis.
profile: default
