"""modik: kinematics of modular, reconfigurable robots.

Rank every configuration of a pool of robot modules on a task path, track
paths with serial arms, and compute forward kinematics and Jacobians, on
plain data and numpy arrays. The numbers are those of the ``modik`` command
line: both call the same Rust library.

>>> import modik
>>> catalog = modik.Catalog.builtin("simple-robot")
>>> path = modik.Path.curve("curved-sinusoid", dt=0.01)
>>> best = modik.rank(catalog, path, top=3)[0]
>>> best["label"]
'(123)'

Long calls release the GIL. Bad input raises ``ValueError`` with the
library's message; a tracking run that fails at a sample raises
``TrackingError`` with the samples before it.

``modik.view`` writes the 3-D page of ``modik view``: a configuration
following the path, to orbit and play in a browser or a notebook.

``modik.distributed`` runs a split ranking on Ray or any executor.
"""

from ._modik import (
    Arm,
    Catalog,
    Path,
    Track,
    TrackingError,
    __version__,
    configuration_count,
    merge,
    rank,
    track,
)
from ._page import Page, view

__all__ = [
    "Arm",
    "Catalog",
    "Page",
    "Path",
    "Track",
    "TrackingError",
    "__version__",
    "configuration_count",
    "merge",
    "rank",
    "track",
    "view",
]
