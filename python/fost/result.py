"""The output of a time-domain run: :class:`Result`."""

from __future__ import annotations

from dataclasses import dataclass, field
from os import PathLike
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from .errors import InputError

__all__ = ["Result"]

# the statistics of a summary that carry the channel's unit (``tz`` is a period, in s)
_AMPLITUDES = ("max", "min", "mean", "std")


def _summary(x: NDArray[np.float64], dt: float) -> dict[str, NDArray[np.float64]]:
    """Per-channel statistics of ``x`` (n_t, n_ch) by name (``fost._core.SUMMARY_STATS``)."""
    table = _core.summary(x, dt)
    return {name: table[:, k].copy() for k, name in enumerate(_core.SUMMARY_STATS)}


@dataclass(frozen=True, eq=False, repr=False)
class Result:
    """Time series of one simulation, SI units, rotations in radians.

    Attributes
    ----------
    time
        Output times (n_t,) in s.
    motion, velocity, acceleration
        Hull DOFs (n_t, n): m, rad; m/s, rad/s; m/s^2, rad/s^2.
    coordinates
        All coordinates y = [x, q] (n_t, n + m), including extra (tank) coordinates.
    forces
        Force components by name, each (n_t, n + m) in N, N m: ``excitation``, ``drift``,
        ``constant``, ``radiation`` (the memory force -mu), ``radiation_added_mass``
        (-A_inf x'', the part that sits in the mass while integrating; the sum of the two is
        HydroDyn's radiation force),
        ``linear_damping``, ``quadratic_damping``, ``restoring``, ``mooring``, ``connector``
        and any extra loads.
    line_tensions
        Mooring line tensions at the fairleads (n_t, n_lines) in N, lines in the order the
        body's ``moorings`` gave them (springs and catenaries).
    connector_tensions
        Connector tensions (n_t, n_connectors) in N.
    wave_elevation
        Wave elevation at the origin (n_t,) in m.
    dof_names
        Names of the n + m coordinates.
    dt
        Integration step (s).
    anchor_tensions, anchor_uplift, laid_lengths
        Per line (n_t, n_lines): tension at the anchor (N), vertical force on the anchor (N;
        > 0: the anchor is pulled up, no line left on the seabed) and the unstretched length
        lying on the seabed (m). A spring carries its tension to the anchor and lays nothing.
    line_names, line_mbl
        Names of the lines and their minimum breaking loads (N, NaN where not given).

    """

    time: NDArray[np.float64]
    motion: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    coordinates: NDArray[np.float64]
    coordinate_velocities: NDArray[np.float64]
    forces: dict[str, NDArray[np.float64]]
    line_tensions: NDArray[np.float64]
    connector_tensions: NDArray[np.float64]
    wave_elevation: NDArray[np.float64]
    dof_names: tuple[str, ...]
    dt: float
    attrs: dict[str, Any] = field(default_factory=dict)
    anchor_tensions: NDArray[np.float64] | None = None
    anchor_uplift: NDArray[np.float64] | None = None
    laid_lengths: NDArray[np.float64] | None = None
    line_names: tuple[str, ...] = ()
    line_mbl: NDArray[np.float64] | None = None

    def __repr__(self) -> str:
        n, m = self.n_dof, self.coordinates.shape[1] - self.n_dof
        span = f"{self.time[0]:g}..{self.time[-1]:g} s" if self.time.size else "empty"
        extra = f" + {m} tank coordinates" if m else ""
        lines = self.line_tensions.shape[1]
        return (
            f"Result({n} DOF{extra}, {self.time.size} samples {span}, dt {self.dt:g} s, "
            f"forces: {', '.join(self.forces) or 'none'}"
            + (f", {lines} line tensions" if lines else "")
            + ")"
        )

    @property
    def n_dof(self) -> int:
        """Number of hull DOFs n."""
        return int(self.motion.shape[1])

    @property
    def output_dt(self) -> float:
        """Spacing of the output times (s)."""
        return float(self.time[1] - self.time[0]) if self.time.size > 1 else self.dt

    def _window(self, start: float | None) -> slice:
        if start is None:
            return slice(None)
        return slice(int(np.searchsorted(self.time, start - 1e-9)), None)

    def statistics(self, *, start: float | None = None, degrees: bool = False) -> Any:
        """Max, min, mean, standard deviation and zero up-crossing period per DOF.

        As the thesis's Tables 4.5/4.6. Computed in Rust (one pass, Welford's variance).

        Parameters
        ----------
        start
            Discard the output before this time (s), e.g. the start-up transient.
        degrees
            Give rotations in degrees (for printing); radians otherwise.

        Returns
        -------
        xarray.Dataset
            Variables ``max``, ``min``, ``mean``, ``std`` (m or rad/deg) and ``tz`` (s), indexed
            by ``dof``; by ``line``: fairlead tensions ``tension_*`` (N), anchor tensions
            ``anchor_tension_*`` (N), ``laid_length_min`` / ``laid_length_max`` (m),
            ``uplift_max`` (largest vertical force on the anchor, N), ``uplift_fraction``
            (fraction of the time the anchor is pulled up) and ``utilisation``
            (``tension_max`` / MBL; NaN without an MBL).

        """
        import xarray as xr

        w = self._window(start)
        x = np.ascontiguousarray(self.motion[w])
        s = _summary(x, self.output_dt)
        n = self.n_dof
        if degrees:
            rot = np.array([i % 6 >= 3 for i in range(n)]) if n % 6 == 0 else np.zeros(n, bool)
            for name in _AMPLITUDES:
                s[name][rot] = np.rad2deg(s[name][rot])
        data = {name: ("dof", col) for name, col in s.items()}
        ds = xr.Dataset(data, coords={"dof": list(self.dof_names[:n])})
        if self.line_tensions.shape[1]:
            t = _summary(np.ascontiguousarray(self.line_tensions[w]), self.output_dt)
            for name in _AMPLITUDES:
                ds[f"tension_{name}"] = ("line", t[name])
            # fraction of the window's samples at which a line carries no tension (slack)
            ds["tension_slack_fraction"] = ("line", (self.line_tensions[w] <= 0).mean(axis=0))
            ds = ds.assign_coords(line=self._line_labels())
            if (
                self.anchor_tensions is not None
                and self.anchor_uplift is not None
                and self.laid_lengths is not None
            ):
                ta = _summary(np.ascontiguousarray(self.anchor_tensions[w]), self.output_dt)
                for name in _AMPLITUDES:
                    ds[f"anchor_tension_{name}"] = ("line", ta[name])
                laid = self.laid_lengths[w]
                ds["laid_length_min"] = ("line", laid.min(axis=0))
                ds["laid_length_max"] = ("line", laid.max(axis=0))
                up = self.anchor_uplift[w]
                ds["uplift_max"] = ("line", up.max(axis=0))
                ds["uplift_fraction"] = ("line", (up > 0).mean(axis=0))
            ds["utilisation"] = ("line", t["max"] / self._mbl())
        ds.attrs["rotation_unit"] = "deg" if degrees else "rad"
        return ds

    def _line_labels(self) -> list[str]:
        n = self.line_tensions.shape[1]
        return (
            list(self.line_names) if len(self.line_names) == n else [f"line{k}" for k in range(n)]
        )

    def _mbl(self) -> NDArray[np.float64]:
        n = self.line_tensions.shape[1]
        if self.line_mbl is None or len(self.line_mbl) != n:
            return np.full(n, np.nan)
        return np.asarray(self.line_mbl, dtype=float)

    def response_spectrum(
        self, *, start: float | None = None, segment: float | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """One-sided response spectra of the motions by Welch's method (computed in Rust).

        Parameters
        ----------
        start
            Discard the output before this time (s).
        segment
            Segment length (s); a quarter of the record (at least 8 samples) by default.

        Returns
        -------
        omega, spectrum
            Frequencies (rad/s) and S_x(w) (n_w, n) in m^2 s/rad, rad^2 s/rad.

        """
        w = self._window(start)
        x = np.ascontiguousarray(self.motion[w])
        nps = x.shape[0] // 4 if segment is None else int(round(segment / self.output_dt))
        nps = max(8, min(nps, x.shape[0]))
        return _core.welch(x, self.output_dt, nps)

    def to_xarray(self) -> Any:
        """All series as an :class:`xarray.Dataset` (coordinates time, dof, line, connector).

        Every variable carries a CF ``units`` attribute (time in s; rotations in rad, recorded
        in the global attribute ``rotations`` and per DOF in the coordinates ``dof_unit`` and
        ``coordinate_unit``).
        """
        import xarray as xr

        from .hydro import DOF_NAMES

        def unit(name: str) -> str:
            return "rad" if name.rsplit("__", 1)[-1] in DOF_NAMES[3:] else "m"

        n = self.n_dof
        coords = {
            "time": self.time,
            "dof": list(self.dof_names[:n]),
            "coordinate": list(self.dof_names),
            "line": self._line_labels(),
            "connector": np.arange(self.connector_tensions.shape[1]),
            "dof_unit": ("dof", [unit(d) for d in self.dof_names[:n]]),
            "coordinate_unit": ("coordinate", [unit(d) for d in self.dof_names]),
        }
        data = {
            "motion": (("time", "dof"), self.motion),
            "velocity": (("time", "dof"), self.velocity),
            "acceleration": (("time", "dof"), self.acceleration),
            "coordinates": (("time", "coordinate"), self.coordinates),
            "coordinate_velocities": (("time", "coordinate"), self.coordinate_velocities),
            "line_tension": (("time", "line"), self.line_tensions),
            "line_mbl": (("line",), self._mbl()),
            "connector_tension": (("time", "connector"), self.connector_tensions),
            "wave_elevation": (("time",), self.wave_elevation),
        }
        for key, arr in (
            ("anchor_tension", self.anchor_tensions),
            ("anchor_uplift", self.anchor_uplift),
            ("laid_length", self.laid_lengths),
        ):
            if arr is not None:
                data[key] = (("time", "line"), arr)
        for name, arr in self.forces.items():
            data[f"force_{name}"] = (("time", "coordinate"), arr)
        attrs = {
            "dt": self.dt,
            **{k: v for k, v in self.attrs.items() if isinstance(v, str | int | float)},
            "rotations": "rad",
        }
        ds = xr.Dataset(data, coords=coords, attrs=attrs)
        units = {
            "time": "s",
            "motion": "m | rad (dof_unit)",
            "velocity": "m/s | rad/s (dof_unit)",
            "acceleration": "m/s^2 | rad/s^2 (dof_unit)",
            "coordinates": "m | rad (coordinate_unit)",
            "coordinate_velocities": "m/s | rad/s (coordinate_unit)",
            "line_tension": "N",
            "connector_tension": "N",
            "wave_elevation": "m",
        }
        for var in ds.variables:
            key = str(var)
            if key in units:
                ds[var].attrs["units"] = units[key]
            elif key.startswith("force_"):
                ds[var].attrs["units"] = "N | N m (force | moment, coordinate_unit m | rad)"
        return ds

    def to_netcdf(self, path: str | PathLike[str]) -> None:
        """Write :meth:`to_xarray` to a NetCDF-4 file (h5netcdf engine)."""
        self.to_xarray().to_netcdf(path, engine="h5netcdf")

    @classmethod
    def from_netcdf(cls, path: str | PathLike[str]) -> Result:
        """Read a result written by :meth:`to_netcdf`."""
        import xarray as xr

        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
        names = tuple(str(c) for c in ds["coordinate"].values)
        forces = {
            str(k)[len("force_") :]: ds[k].values
            for k in ds.data_vars
            if str(k).startswith("force_")
        }
        if "dt" not in ds.attrs:
            raise InputError(f"{path}: not a fost result (no dt attribute)")
        return cls(
            time=ds["time"].values,
            motion=ds["motion"].values,
            velocity=ds["velocity"].values,
            acceleration=ds["acceleration"].values,
            coordinates=ds["coordinates"].values,
            coordinate_velocities=ds["coordinate_velocities"].values,
            forces=forces,
            line_tensions=ds["line_tension"].values,
            connector_tensions=ds["connector_tension"].values,
            wave_elevation=ds["wave_elevation"].values,
            dof_names=names,
            dt=float(ds.attrs["dt"]),
            attrs={k: v for k, v in ds.attrs.items() if k not in ("dt", "rotations")},
            anchor_tensions=ds["anchor_tension"].values if "anchor_tension" in ds else None,
            anchor_uplift=ds["anchor_uplift"].values if "anchor_uplift" in ds else None,
            laid_lengths=ds["laid_length"].values if "laid_length" in ds else None,
            line_names=tuple(str(x) for x in ds["line"].values),
            line_mbl=ds["line_mbl"].values if "line_mbl" in ds else None,
        )
