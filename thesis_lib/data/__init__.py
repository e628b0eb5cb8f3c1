"""The data layer: one sample record, real-format readers, protocols and synthetic data.

Import the module you need; this package file stays light (no scipy/tqdm at import):

- :mod:`.sample` the :class:`Sample` record; :mod:`.errors` :class:`DatasetFormatError`;
  :mod:`.layouts` joint layouts; :mod:`.safe_pickle` restricted unpickling.
- Readers: :mod:`.ntu` (NTU RGB+D ``.skeleton``, names, missing lists), :mod:`.ntu_statistics`
  (per-sample metadata tables), :mod:`.utd_mhad` (``.mat``), :mod:`.pku_mmd` (skeleton, labels,
  splits, action names), :mod:`.basic_motions` (UEA ``.ts``); :mod:`.loading` runs a reader over
  a folder with ``on_error="raise"|"skip"``.
- :mod:`.splits` evaluation protocols (cross-subject/view/setup, one-shot).
- :mod:`.synthetic` generators used where the real data is absent (results marked synthetic).
- :mod:`.inspect` the ``python -m thesis_lib inspect PATH`` command.
"""

from .errors import DatasetFormatError
from .sample import SIGNAL_AXES, SKELETON_AXES, Sample

__all__ = ["DatasetFormatError", "Sample", "SIGNAL_AXES", "SKELETON_AXES"]
