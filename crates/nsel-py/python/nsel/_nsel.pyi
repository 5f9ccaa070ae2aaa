"""Type stubs of the compiled module nsel._nsel (hand-written; checked with mypy --strict and
mypy.stubtest). Units: m, m/s, s, rad unless a name says otherwise."""

from os import PathLike
from typing import Any, Final, Literal, TypeAlias, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

_F64: TypeAlias = NDArray[np.float64]
_I64: TypeAlias = NDArray[np.int64]
_Strategy: TypeAlias = Literal["feedback", "shooting"]
_Solver: TypeAlias = Literal["structured", "clarabel"]
_BurnLocations: TypeAlias = Literal["grid", "free"]
_Model: TypeAlias = Literal["perturbed", "two-body"]

__all__ = [
    "MU_EARTH",
    "AccuracyReport",
    "Dynamics",
    "InfeasibleError",
    "InvalidInputError",
    "NselError",
    "Opm",
    "Plan",
    "Scenario",
    "ScenarioFileError",
    "ScenarioNotFoundError",
    "ScenarioReadError",
    "ShootingError",
    "SolverError",
    "Spacecraft",
    "Trajectory",
    "__version__",
    "cartesian_from_classical",
    "cartesian_from_nonsingular",
    "classical_from_cartesian",
    "classical_from_nonsingular",
    "control_matrix",
    "gve_matrix",
    "hill_map",
    "hill_state",
    "linear_map_accuracy",
    "monte_carlo_chunk",
    "nonsingular_from_cartesian",
    "nonsingular_from_classical",
    "plan",
    "propagate",
    "read_opm",
    "solve_impulses",
]

__version__: Final[str]
#: Earth's gravitational parameter, m^3/s^2.
MU_EARTH: Final[float]

class NselError(Exception):
    """Base class of every error raised by nsel."""

class InvalidInputError(NselError, ValueError):
    """An invalid argument (non-finite, out of domain, wrong shape, bad spacing, ...)."""

class ScenarioFileError(InvalidInputError):
    """A scenario file whose content is invalid."""

    path: str | None
    key: str | None

class ScenarioReadError(NselError, OSError):
    """A scenario file that cannot be read."""

class ScenarioNotFoundError(ScenarioReadError, FileNotFoundError):
    """A scenario file that does not exist."""

class InfeasibleError(NselError):
    """The burns cannot produce the requested element change (or its execution escaped)."""

    residual: float | None
    elements: list[str]

class SolverError(NselError):
    """The conic solver stopped without solving the problem."""

    status: str

class ShootingError(SolverError):
    """Shooting did not reach the target within its iteration cap (status 'not_converged')."""

    iterations: int
    residual_a_m: float
    residual_max: float

# Element conversions: a (6,) vector or an (n, 6) batch in, the same shape out.
def nonsingular_from_classical(coe: ArrayLike) -> _F64: ...
def classical_from_nonsingular(nse: ArrayLike) -> _F64: ...
def cartesian_from_classical(coe: ArrayLike, mu: float = ...) -> tuple[_F64, _F64]: ...
def cartesian_from_nonsingular(nse: ArrayLike, mu: float = ...) -> tuple[_F64, _F64]: ...
def classical_from_cartesian(r: ArrayLike, v: ArrayLike, mu: float = ...) -> _F64: ...
def nonsingular_from_cartesian(r: ArrayLike, v: ArrayLike, mu: float = ...) -> _F64: ...

# Relative motion and the linear maps.
def hill_state(r_chief: ArrayLike, v_chief: ArrayLike, r_deputy: ArrayLike, v_deputy: ArrayLike) -> _F64: ...
def hill_map(nse_chief: ArrayLike, mu: float = ...) -> _F64: ...
def gve_matrix(nse: ArrayLike, mu: float = ...) -> _F64: ...
def control_matrix(nse: ArrayLike, burn_spacing: float, mu: float = ...) -> _F64: ...
@final
class AccuracyReport:
    """Accuracy of the linear map and of HCW against exact relative motion (Sec II.D)."""

    @property
    def time(self) -> _F64: ...
    @property
    def separation(self) -> _F64: ...
    @property
    def linear_map_position_error(self) -> _F64: ...
    @property
    def linear_map_velocity_error(self) -> _F64: ...
    @property
    def hcw_position_error(self) -> _F64: ...
    @property
    def hcw_velocity_error(self) -> _F64: ...
    @property
    def linear_map_max(self) -> tuple[float, float]: ...
    @property
    def hcw_max(self) -> tuple[float, float]: ...

def linear_map_accuracy(
    chief: ArrayLike,
    deputy: ArrayLike,
    orbits: float = 5.0,
    samples: int = 2000,
    mu: float = ...,
) -> AccuracyReport: ...

# Planning.
@final
class Scenario:
    """A correction problem: initial state, target, burn spacing, revolutions, strategy, mu."""

    def __new__(
        cls,
        initial: ArrayLike,
        target: ArrayLike,
        burn_spacing_deg: float,
        revolutions: int,
        mu: float = ...,
        strategy: _Strategy = "feedback",
        solver: _Solver = "structured",
        name: str | None = None,
        epoch: str | None = None,
        mass_kg: float | None = None,
        isp_s: float | None = None,
        dynamics: Dynamics | None = None,
        spacecraft: Spacecraft | None = None,
        dlambda: float | None = None,
        burn_locations: _BurnLocations = "grid",
    ) -> Scenario: ...
    @staticmethod
    def from_file(path: str | PathLike[str]) -> Scenario: ...
    @staticmethod
    def paper_example(k: int) -> Scenario: ...
    def with_strategy(self, strategy: _Strategy) -> Scenario: ...
    def with_solver(self, solver: _Solver) -> Scenario: ...
    def plan(self) -> Plan: ...
    def __reduce__(self) -> tuple[Any, tuple[bytes]]: ...
    @staticmethod
    def _from_bytes(data: bytes) -> Scenario: ...
    @property
    def name(self) -> str | None: ...
    @property
    def errors_seed(self) -> int: ...
    @property
    def mu(self) -> float: ...
    @property
    def burn_spacing_deg(self) -> float: ...
    @property
    def burns_per_revolution(self) -> int: ...
    @property
    def revolutions(self) -> int: ...
    @property
    def strategy(self) -> _Strategy: ...
    @property
    def solver(self) -> _Solver: ...
    @property
    def initial_state(self) -> tuple[_F64, _F64]: ...
    @property
    def target(self) -> _F64: ...

@final
class Plan:
    """A planned and executed maneuver sequence."""

    @property
    def total_dv(self) -> float: ...
    @property
    def total_lower_bound(self) -> float: ...
    @property
    def revolution_costs(self) -> _F64: ...
    @property
    def lower_bounds(self) -> _F64: ...
    @property
    def gaps(self) -> _F64: ...
    @property
    def certificates(self) -> list[str]: ...
    @property
    def primer_max(self) -> _F64: ...
    @property
    def statuses(self) -> list[str]: ...
    @property
    def iterations(self) -> _I64: ...
    @property
    def shooting_iterations(self) -> _I64: ...
    @property
    def residuals(self) -> _F64: ...
    @property
    def burns_per_revolution(self) -> int: ...
    @property
    def burn_revolution(self) -> _I64: ...
    @property
    def burn_index(self) -> _I64: ...
    @property
    def burn_longitude(self) -> _F64: ...
    @property
    def burn_time(self) -> _F64: ...
    @property
    def dv_rtn(self) -> _F64: ...
    @property
    def dv_inertial(self) -> _F64: ...
    @property
    def dv_magnitude(self) -> _F64: ...
    @property
    def final_error(self) -> dict[str, float]: ...
    @property
    def final_error_nonsingular(self) -> dict[str, float]: ...
    @property
    def final_state(self) -> tuple[_F64, _F64]: ...
    @property
    def final_time(self) -> float: ...
    @property
    def converged(self) -> bool: ...
    @property
    def history_time(self) -> _F64: ...
    @property
    def history_classical(self) -> _F64: ...
    @property
    def history_nonsingular(self) -> _F64: ...
    @property
    def history_phase_error(self) -> _F64 | None: ...
    @property
    def history_error(self) -> _F64: ...
    @property
    def scenario(self) -> Scenario: ...
    def __reduce__(self) -> tuple[Any, tuple[bytes]]: ...
    @staticmethod
    def _from_bytes(data: bytes) -> Plan: ...
    def to_opm(self, creation_date: str | None = None) -> str: ...
    def to_oem(self, step_s: float = 600.0, creation_date: str | None = None) -> str: ...
    def to_json(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def plot(self) -> tuple[Any, Any]:
        """(burns, errors) matplotlib figures; needs the 'plot' extra."""

def plan(
    initial: ArrayLike,
    target: ArrayLike,
    burn_spacing_deg: float,
    revolutions: int,
    mu: float = ...,
    strategy: _Strategy = "feedback",
    solver: _Solver = "structured",
    epoch: str | None = None,
    mass_kg: float | None = None,
    isp_s: float | None = None,
    dynamics: Dynamics | None = None,
    spacecraft: Spacecraft | None = None,
    dlambda: float | None = None,
    burn_locations: _BurnLocations = "grid",
) -> Plan: ...

# CCSDS messages.
@final
class Opm:
    """An OPM as read: the state in EME2000, its epoch, GM, spacecraft parameters, maneuvers."""

    @property
    def epoch(self) -> str: ...
    @property
    def time_system(self) -> str: ...
    @property
    def frame(self) -> str: ...
    @property
    def object_name(self) -> str: ...
    @property
    def object_id(self) -> str: ...
    @property
    def r(self) -> _F64: ...
    @property
    def v(self) -> _F64: ...
    @property
    def mu(self) -> float | None: ...
    @property
    def mass_kg(self) -> float | None: ...
    @property
    def srp_area_m2(self) -> float | None: ...
    @property
    def srp_coeff(self) -> float | None: ...
    @property
    def maneuver_epochs(self) -> list[str]: ...
    @property
    def maneuver_frames(self) -> list[str]: ...
    @property
    def maneuver_dv(self) -> _F64: ...
    @property
    def maneuver_duration(self) -> _F64: ...
    @property
    def maneuver_delta_mass(self) -> list[float | None]: ...

def read_opm(path: str | PathLike[str]) -> Opm: ...
def solve_impulses(b: ArrayLike, de: ArrayLike, solver: _Solver = "structured") -> tuple[_F64, float, float]: ...

# Monte Carlo (nsel.batch spreads the chunks over a process pool or Dask).
def monte_carlo_chunk(
    scenario: Scenario, start: int, count: int, seed: int | None = None
) -> tuple[_F64, _F64, NDArray[np.bool_], list[str]]: ...

# Free drift.
@final
class Dynamics:
    """The dynamical model of a propagation ("perturbed" or "two-body") and its force switches."""

    def __new__(
        cls,
        model: _Model = "perturbed",
        gravity: tuple[int, int] = (8, 8),
        sun: bool = True,
        moon: bool = True,
        srp: bool = True,
        ut1_minus_utc_s: float = 0.0,
    ) -> Dynamics: ...
    @property
    def model(self) -> str: ...
    @property
    def gravity(self) -> tuple[int, int]: ...
    @property
    def sun(self) -> bool: ...
    @property
    def moon(self) -> bool: ...
    @property
    def srp(self) -> bool: ...
    @property
    def ut1_minus_utc_s(self) -> float: ...

@final
class Spacecraft:
    """Mass [kg], area facing the Sun [m^2] and Cr, for solar radiation pressure."""

    def __new__(
        cls, mass_kg: float | None = None, srp_area_m2: float | None = None, cr: float | None = None
    ) -> Spacecraft: ...
    @property
    def mass_kg(self) -> float | None: ...
    @property
    def srp_area_m2(self) -> float | None: ...
    @property
    def cr(self) -> float | None: ...

@final
class Trajectory:
    """A sampled free drift: n samples, the first at the start; EME2000, SI units."""

    @property
    def model(self) -> str: ...
    @property
    def mu(self) -> float: ...
    @property
    def t(self) -> _F64: ...
    @property
    def r(self) -> _F64: ...
    @property
    def v(self) -> _F64: ...
    @property
    def longitude_deg(self) -> _F64: ...
    @property
    def latitude_deg(self) -> _F64: ...
    @property
    def epochs(self) -> list[str]: ...
    @property
    def classical(self) -> _F64: ...
    @property
    def nonsingular(self) -> _F64: ...
    @property
    def mean_longitude_drift_deg_day(self) -> float: ...
    def __len__(self) -> int: ...

def propagate(
    r: ArrayLike,
    v: ArrayLike,
    epoch: str,
    duration_s: float,
    step_s: float = 600.0,
    dynamics: Dynamics | None = None,
    spacecraft: Spacecraft | None = None,
) -> Trajectory: ...
