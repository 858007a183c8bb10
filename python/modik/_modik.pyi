"""Type stubs of the ``modik._modik`` extension (written by hand; the
docstrings are on the objects themselves)."""

from os import PathLike
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
SortKey = Literal["feasible", "cost", "actuation", "inertia", "error", "mean-error", "max-error", "operations"]
Method = Literal["auto", "simple-ik", "planar", "track"]
Placement = Literal["absolute", "path-at-tool", "tool-at-path"]
Start = Literal["free", "lower", "middle"]
Mode = Literal["newton", "closed-loop", "open-loop"]
Limits = Literal["enforce", "report", "reject"]
Solver = Literal["svd", "normal-equations"]
CurveName = Literal["curved-sinusoid", "circle", "planar-sinusoid", "arm-sinusoid"]
JointKind = Literal["revolute", "prismatic"]

def _names() -> Dict[str, List[str]]:
    """The names each choice accepts, read from the library's enums, by the
    alias above that spells them (``"Placement"`` → ``["absolute",
    "path-at-tool", "tool-at-path"]``); a test hook (tests/test_names.py
    checks these aliases against it), not part of the API."""

class TrackingError(RuntimeError):
    sample: int
    completed: Optional[Track]

class Catalog:
    @staticmethod
    def from_toml(text: str, source: str = "toml text") -> Catalog: ...
    @staticmethod
    def from_json(text: str, source: str = "json text") -> Catalog: ...
    @staticmethod
    def from_file(path: Union[str, PathLike[str]]) -> Catalog: ...
    @staticmethod
    def builtin(name: Literal["simple-robot", "three-stage-robot"]) -> Catalog: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def labels(self) -> List[str]: ...
    def __len__(self) -> int: ...
    def to_toml(self) -> str: ...
    def to_json(self) -> str: ...
    def arm(self, label: str) -> Arm: ...
    def to_urdf(self, label: str) -> str: ...
    def configurations(self) -> List[str]: ...
    @classmethod
    def _restore(cls, json: str, source: str) -> Catalog: ...

class Arm:
    @staticmethod
    def from_toml(text: str) -> Arm: ...
    @staticmethod
    def from_json(text: str) -> Arm: ...
    @staticmethod
    def from_urdf(text: str, base: Optional[str] = None, tip: Optional[str] = None) -> Arm: ...
    @staticmethod
    def from_file(
        path: Union[str, PathLike[str]], base: Optional[str] = None, tip: Optional[str] = None
    ) -> Arm: ...
    @staticmethod
    def from_timor(path: Union[str, PathLike[str]], assembly: str) -> Arm: ...
    @staticmethod
    def builtin(name: Literal["arm"]) -> Arm: ...
    @property
    def dof(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def joint_kinds(self) -> List[JointKind]: ...
    @property
    def q_start(self) -> List[float]: ...
    def fk(self, q: ArrayLike) -> npt.NDArray[np.float64]: ...
    def jacobian(self, q: ArrayLike) -> npt.NDArray[np.float64]: ...
    def to_json(self) -> str: ...

class Path:
    def __init__(
        self, points: ArrayLike, times: Optional[ArrayLike] = None, source: Optional[str] = None
    ) -> None: ...
    @staticmethod
    def curve(name: CurveName, dt: Optional[float] = None, points: Optional[int] = None) -> Path: ...
    @property
    def points(self) -> npt.NDArray[np.float64]: ...
    @property
    def times(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def source(self) -> str: ...
    def __len__(self) -> int: ...

class Track:
    @property
    def q(self) -> npt.NDArray[np.float64]: ...
    @property
    def achieved(self) -> npt.NDArray[np.float64]: ...
    @property
    def targets(self) -> npt.NDArray[np.float64]: ...
    @property
    def error(self) -> npt.NDArray[np.float64]: ...
    @property
    def diagnostics(self) -> Dict[str, npt.NDArray[Any]]: ...
    @property
    def configuration_error(self) -> Optional[npt.NDArray[np.float64]]: ...
    def __len__(self) -> int: ...

def rank(
    catalog: Catalog,
    path: Union[Path, ArrayLike],
    *,
    top: Optional[int] = None,
    sort_by: SortKey = "feasible",
    weights: Optional[Mapping[str, float]] = None,
    method: Method = "auto",
    placement: Placement = "absolute",
    start: Start = "free",
    verify: Union[int, Literal["all", "none"]] = "all",
    dedup: bool = True,
    tolerance: float = 1e-6,
    shard: Optional[Tuple[int, int]] = None,
    threads: Optional[int] = None,
    max_configurations: Optional[int] = None,
) -> Any:
    """A list of result dicts (docs/search-json.md), or with ``shard`` the
    part as a JSON string."""

def merge(
    parts: Sequence[str], top: Optional[int] = None, *, threads: Optional[int] = None
) -> List[Dict[str, Any]]: ...
def configuration_count(catalog: Catalog) -> int: ...
def track(
    arm: Arm,
    path: Union[Path, ArrayLike],
    *,
    mode: Optional[Mode] = None,
    start: Union[ArrayLike, Literal["free"], None] = None,
    limits: Limits = "enforce",
    solver: Optional[Solver] = None,
    increments_from: Optional[Tuple[Catalog, str]] = None,
) -> Track: ...
def view(
    catalog: Catalog,
    label: str,
    path: Union[Path, ArrayLike],
    file: Optional[Union[str, "PathLike[str]"]] = None,
    *,
    method: Method = "auto",
    placement: Placement = "absolute",
    start: Start = "free",
) -> str:
    """The HTML page of ``modik view`` (``modik.view`` wraps it in a
    ``Page``)."""
