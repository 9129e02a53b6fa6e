"""Type stubs of the compiled core (`tmdopt._core`)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
BoundsLike = Union[Sequence[Tuple[float, float]], Tuple[np.ndarray, np.ndarray], "Problem", Any]

class EvaluationError(RuntimeError):
    """An evaluation failed; `result` holds a failed run's partial result."""

    result: Any

def problems() -> List[Dict[str, Any]]:
    """The problem catalogue: `name`, `aliases`, `summary`, `ioh_id`."""

def suite(name: str) -> List[Dict[str, Any]]:
    """A benchmark suite's problems (`"rw"`): `name`, `ioh_id`, `summary`, `unit`, `budget`, `best_known`, `x`, `config`, `seed`."""

def optimizers() -> List[Dict[str, Any]]:
    """The optimiser catalogue: `name`, `aliases`, `summary`, `checkpoints`, `multi_objective`."""

class Problem:
    """A problem of the catalogue, from the keys of a run config's `[problem]`."""

    def __init__(self, name: str, seed: int = 0, **params: Any) -> None: ...
    @staticmethod
    def from_toml(path: Union[str, PathLike]) -> "Problem": ...
    @property
    def name(self) -> str: ...
    @property
    def dim(self) -> int: ...
    @property
    def bounds(self) -> Tuple[np.ndarray, np.ndarray]: ...
    @property
    def n_objectives(self) -> int: ...
    @property
    def n_constraints(self) -> int: ...
    @property
    def variable_names(self) -> List[str]: ...
    @property
    def variable_units(self) -> List[str]: ...
    @property
    def objective_names(self) -> List[str]: ...
    @property
    def known_optimum(self) -> Optional[float]: ...
    @property
    def best_known(self) -> Optional[float]: ...
    @property
    def seed(self) -> int: ...
    @property
    def params(self) -> Dict[str, Any]: ...
    @property
    def initial_points(self) -> np.ndarray: ...
    @property
    def warnings(self) -> List[str]: ...
    def evaluate(
        self, x: ArrayLike, on_error: str = "raise", return_constraints: bool = False
    ) -> Union[float, np.ndarray, Tuple[np.ndarray, np.ndarray]]: ...
    def details(self, x: ArrayLike) -> Dict[str, Any]: ...
    def __reduce__(self) -> Any: ...

class Optimizer:
    """Ask-tell over an optimiser of the catalogue."""

    def __init__(
        self,
        name: str,
        bounds: BoundsLike,
        seed: int = 0,
        budget: Union[int, Dict[str, Any], None] = None,
        n_objectives: int = 1,
        n_constraints: int = 0,
        reference_point: Optional[Sequence[float]] = None,
        initial_points: Optional[ArrayLike] = None,
        **options: Any,
    ) -> None: ...
    def ask(self) -> np.ndarray: ...
    def tell(self, x: ArrayLike, values: ArrayLike, g: Optional[ArrayLike] = None) -> None: ...
    @property
    def best(self) -> Optional[Tuple[np.ndarray, float]]: ...
    @property
    def stop(self) -> Optional[str]: ...
    @property
    def name(self) -> str: ...
    def result(self) -> Any: ...
    def state(self) -> bytes: ...
    @staticmethod
    def from_state(state: bytes) -> "Optimizer": ...

def minimize(fun: Any, **kwargs: Any) -> Dict[str, Any]: ...
def simulate(config: Union[str, Dict[str, Any], None] = None, **overrides: Any) -> Dict[str, Any]: ...
def design(
    method: str = "den-hartog",
    mass: Optional[float] = None,
    node: Optional[int] = None,
    floor: Optional[int] = None,
    config: Optional[str] = None,
) -> Dict[str, Any]: ...
