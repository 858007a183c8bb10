"""``modik.view``: the page of ``modik view``, as a string that notebooks
show."""

from __future__ import annotations

import html
from os import PathLike
from typing import Any, Optional, Union

from . import _modik


class Page(str):
    """A self-contained HTML page (a ``str``); Jupyter shows it in a frame."""

    def _repr_html_(self) -> str:
        return (
            '<iframe style="width: 100%; height: 520px; border: 0" sandbox="allow-scripts" srcdoc="'
            + html.escape(self, quote=True)
            + '"></iframe>'
        )


def view(
    catalog: _modik.Catalog,
    label: str,
    path: Any,
    file: Optional[Union[str, PathLike]] = None,
    *,
    method: str = "auto",
    placement: str = "absolute",
    start: str = "lower",
) -> Page:
    """The 3-D page of configuration ``label`` of ``catalog`` following
    ``path`` (a ``Path`` or an ``(n, 3)`` array), as ``modik view CATALOG
    --configuration LABEL`` writes it: the same bytes for the same inputs.
    It is evaluated as ``rank`` evaluates it (``method``, ``placement`` and
    ``start`` as there) and drawn along the exact tracker's run. Written to
    ``file`` when given; returned as a ``Page``, a ``str`` that a notebook
    shows."""
    return Page(
        _modik.view(
            catalog, label, path, file, method=method, placement=placement, start=start
        )
    )
