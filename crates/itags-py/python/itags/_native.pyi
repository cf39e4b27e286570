"""Type stubs of the extension module behind ``itags``."""

import os
from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Tuple, Union

_Document = Dict[str, Any]
"""A JSON document as Python data (what ``json.load`` gives)."""

_Source = Union[_Document, str, "os.PathLike[str]"]
"""A document, its JSON text, or the path of its file."""

_Point = Union[Tuple[float, float], Sequence[float], str]
"""``(x, y)`` in metres, or the name of one of the problem's places."""

_Algorithm = Literal["itags", "sequential", "exact", "cfla", "cfla2", "ccf"]
_Planner = Literal["visibility", "lazy-prm", "straight"]

__all__ = ["ProblemWarning", "ValidationError", "__version__", "generate", "path", "read_results", "render", "run", "schedule", "set_max_file_size", "solve", "to_json", "validate", "verify"]

__version__: str

class ProblemWarning(UserWarning):
    """Something suspicious in a problem that still loads."""

class ValidationError(ValueError):
    """A problem that validation rejects."""

    diagnostics: List[_Document]
    """The findings, as ``validate`` returns them."""

def solve(
    problem: _Source,
    *,
    algorithm: Optional[_Algorithm] = None,
    alpha: Optional[float] = None,
    planner: Optional[_Planner] = None,
    time_limit: Optional[float] = None,
    node_limit: Optional[int] = None,
    memory_limit: Optional[Union[int, str]] = None,
    evaluate: Optional[Union[Literal["all"], int]] = None,
    improve: Optional[float] = None,
    step: Optional[float] = None,
    seed: Optional[int] = None,
    dive: Optional[bool] = None,
    progress: Optional[Callable[[Dict[str, Any]], None]] = None,
) -> _Document: ...
def validate(problem: _Source) -> List[_Document]: ...
def verify(problem: _Source, solution: _Source) -> List[_Document]: ...
def schedule(
    problem: _Source,
    allocation: Union[Dict[str, List[str]], str, "os.PathLike[str]"],
    *,
    planner: Optional[_Planner] = None,
    seed: Optional[int] = None,
) -> _Document: ...
def path(
    problem: _Source,
    species: str,
    start: _Point,
    goal: _Point,
    *,
    planner: Optional[_Planner] = None,
    seed: Optional[int] = None,
) -> _Document: ...
def generate(
    domain: Literal["icra2021", "emergency", "mrta"],
    count: Optional[int] = None,
    seed: Optional[int] = None,
    robots: Optional[Union[int, Tuple[int, int]]] = None,
    tasks: Optional[Union[int, Tuple[int, int]]] = None,
    map: Optional[Union[str, "os.PathLike[str]"]] = None,
    *,
    scale: Optional[float] = None,
    roof_survivors: Optional[float] = None,
    skills: Optional[int] = None,
    precedence: Optional[int] = None,
    return_depot: bool = False,
) -> List[_Document]: ...
def render(
    problem: _Source,
    solution: Optional[_Source] = None,
    path: Optional[Union[str, "os.PathLike[str]"]] = None,
    scale: float = 1.0,
    *,
    force: bool = False,
) -> Optional[str]: ...
def run(
    problem: _Source,
    config: str = "itags:0.5",
    *,
    time_limit: Optional[float] = None,
    open_limit: Optional[int] = None,
    memory_limit: Optional[Union[int, str]] = None,
    improve: Optional[float] = None,
    seed: Optional[int] = None,
    name: Optional[str] = None,
) -> _Document: ...
def read_results(path: Union[str, "os.PathLike[str]"]) -> List[_Document]: ...
def set_max_file_size(size: Union[int, str]) -> int: ...
def to_json(document: Any) -> str: ...
