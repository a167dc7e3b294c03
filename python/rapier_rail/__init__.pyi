import os
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np

__version__: str
__all__: List[str]

class InputError(ValueError): ...

class SimulationError(RuntimeError):
    partial: Simulation
    derailment: Optional[Dict[str, Any]]

class Derailed(SimulationError): ...

ArrayLike = float | List[float] | np.ndarray

class Table:
    columns: Dict[str, np.ndarray]
    study: Any
    def __init__(self, columns: Dict[str, np.ndarray]) -> None: ...
    def __getitem__(self, name: str) -> np.ndarray: ...
    def __len__(self) -> int: ...
    def keys(self) -> Any: ...
    def to_pandas(self) -> Any: ...

def contact(
    load_n: ArrayLike, shift_m: ArrayLike = 0.0, yaw_rad: ArrayLike = 0.0, *,
    wheel: Optional[str] = None, rail: Optional[str] = None,
    rail_inclination: Optional[float] = None, gauge_m: Optional[float] = None,
    flange_back_m: Optional[float] = None, radius_m: Optional[float] = None,
    youngs_pa: Optional[float] = None, poisson: Optional[float] = None,
    friction: Optional[float] = None, speed_m_s: Optional[float] = None,
    pitch_velocity_rad_s: Optional[float] = None, zones: bool = False,
) -> Dict[str, Any] | Table: ...
def pressure(
    load_n: ArrayLike, shift_m: ArrayLike = 0.0, yaw_rad: ArrayLike = 0.0, *,
    wheel: Optional[str] = None,
    rail: Optional[str] = None, rail_inclination: Optional[float] = None,
    gauge_m: Optional[float] = None, flange_back_m: Optional[float] = None,
    radius_m: Optional[float] = None, youngs_pa: Optional[float] = None,
    poisson: Optional[float] = None, friction: Optional[float] = None,
    speed_m_s: Optional[float] = None, zones: bool = False, grid_m: Optional[float] = None,
    pitch_velocity_rad_s: Optional[float] = None, tangential: bool = False,
) -> Dict[str, Any] | Table: ...
def conicity(
    *, wheel: Optional[str] = None, rail: Optional[str] = None,
    rail_inclination: Optional[float] = None, gauge_m: Optional[float] = None,
    flange_back_m: Optional[float] = None, radius_m: Optional[float] = None,
    roll: bool = True,
) -> Dict[str, np.ndarray]: ...
def modes(
    urdf_path: os.PathLike[str] | str, vertical: bool = False, *,
    speed_kmh: Optional[float] = None, conicity: Optional[float] = None,
    contact_stiffness_n_per_m: Optional[float] = None, contact_damping_n_s_per_m: float = 0.0,
) -> List[Dict[str, Any]]: ...
def statics(
    urdf_path: os.PathLike[str] | str,
    loads: Optional[Dict[str, Tuple[float, float, float]]] = None,
) -> Dict[str, Any]: ...
def critical_speed(
    urdf_path: os.PathLike[str] | str, *, from_kmh: Optional[float] = None,
    to_kmh: Optional[float] = None, linear_only: bool = False, rail: Optional[str] = None,
    rail_inclination: Optional[float] = None, gauge_m: Optional[float] = None,
    conicity: Optional[float] = None, conicity_amplitude_m: Optional[float] = None,
    out_dir: os.PathLike[str] | str | None = None,
) -> Dict[str, Any]: ...

class Vehicle:
    name: str
    total_mass_kg: float
    bodies: List[Dict[str, Any]]
    elements: List[Dict[str, Any]]
    def __init__(self, text: str, path: str) -> None: ...
    @classmethod
    def from_urdf(cls, path: os.PathLike[str] | str) -> Vehicle: ...
    def element(self, name: str) -> Dict[str, Any]: ...
    def with_element(self, name: str, **attributes: Any) -> Vehicle: ...
    def to_urdf(self) -> str: ...
    def save(self, path: os.PathLike[str] | str) -> str: ...

class Scenario:
    def __init__(self, *, path: os.PathLike[str] | str | None = None, **keys: Any) -> None: ...
    @classmethod
    def from_file(cls, path: os.PathLike[str] | str) -> Scenario: ...
    def replace(self, **changes: Any) -> Scenario: ...
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    def keys(self) -> Dict[str, Any]: ...
    def __getitem__(self, key: str) -> Any: ...
    def to_toml(self) -> str: ...

def track(
    track_path: os.PathLike[str] | str, load_n: float, speed_kmh: float, *,
    foundation: Optional[str] = None,
) -> Dict[str, Any]: ...

class Simulation:
    summary: Dict[str, Any]
    wheels: Dict[str, Any]
    def __init__(self, summary: Dict[str, Any], wheels: Dict[str, Any]) -> None: ...
    def to_pandas(self) -> Any: ...

def simulate(
    scenario_path: os.PathLike[str] | str | Scenario,
    speed_kmh: Optional[float] = None,
    out_dir: os.PathLike[str] | str | None = None,
    progress: Optional[Callable[[float, float], None]] = None,
    friction: Optional[float] = None,
) -> Simulation: ...
def study(
    study_path: os.PathLike[str] | str, out_dir: os.PathLike[str] | str, resume: bool = False,
) -> Any: ...
def sweep(
    scenario_path: os.PathLike[str] | str | Scenario, *, speed_kmh: Optional[ArrayLike] = None,
    friction: Optional[ArrayLike] = None, threads: Optional[int] = None,
) -> Any: ...
