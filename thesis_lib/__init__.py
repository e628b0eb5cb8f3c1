"""thesis_lib: a reproducible study of Memmesheimer (2022), "On the Recognition of Human
Activities and the Evaluation of Its Imitation by Robotic Systems".

The notebooks in ``notebooks/`` tell the story chapter by chapter; every computation they show
lives here, one module per concept, with tests under ``tests/``.
"""

__version__ = "0.1.0"
