"""Evaluation metrics, one module per family.

* ``trajectory``: SE(3) poses, the inverse motion-compensation operator, APE / RPE, the effect
  metric and the trajectory error of the Simitate benchmark (thesis Ch. 7, Sec. 7.4).
* ``cli``: the ``python -m thesis_lib evaluate KIND`` command.

Other families (classification, segmentation, ...) live beside these. The package imports
nothing on its own, so ``import thesis_lib.metrics.X`` only pays for ``X``.
"""
