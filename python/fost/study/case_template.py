"""The commented case template that ``fost case --template`` prints.

It is a working case: with ``file`` pointing at a coefficient file of a 35 m box (the shipped
``fost_hull.nc``), ``fost run`` runs it as it is (the test suite does).
"""

from __future__ import annotations

__all__ = ["TEMPLATE"]

TEMPLATE = """\
# fost case file: `fost run case.toml` runs the whole study (frequency domain, kernels, decay
# tests, regular and irregular waves) for this structure and writes case/report.html.
# SI units throughout: m, kg, s, N, rad. Paths are relative to this file. Lines starting with #
# are comments; optional keys show their default. Misspelt keys are reported, not ignored.

title = "My storage hull"            # the report's title (default: the file's name)

[hull]
file = "hull.nc"                     # coefficients: WAMIT .out/.1/.3/.hst, Capytaine .nc, AQWA .LIS
# Outer dimensions of the hull, centred on the reference point of the coefficient file; used
# only to check that every tank lies inside the hull (the FOST hull files state them).
# length = 35.0                      # along x (m)
# breadth = 35.0                     # along y (m)
# draft = 12.886                     # keel below the waterline (m)

[mass]                               # the dry structure, liquid in the tanks excluded
mass = 1.479e7                       # kg, > 0
center_of_gravity = [0.0, 0.0, -5.0] # x, y, z of G (m), z up from the waterline
radii_of_gyration = [12.0, 12.0, 15.0]  # roll, pitch, yaw about G (m), > 0
# matrix = [[...], ...]              # or the 6 x 6 mass matrix about the reference point

# hydrostatics = [[...], ...]        # 6 x 6 restoring (N/m, N m/rad) including the weight of
                                     # the structure; default: the hull file's, less the
                                     # tanks' liquid (each tank supplies its own)

[damping]                            # viscous damping added to the radiation damping
ratio = [0.02, 0.02, 0.0, 0.02, 0.02, 0.0]  # fraction of critical per DOF, surge .. yaw
# linear = [[...], ...]              # 6 x 6 linear damping (N s/m, N m s/rad), added

[[tanks]]                            # one table per tank; the 'filled' case lets it slosh,
shape = "rectangle"                  # the 'solid' case freezes it. "rectangle" or "cylinder"
length = 20.0                        # rectangle: along the tank's x (m)
breadth = 20.0                       # rectangle: along the tank's y (m)
# heading = 0.0                      # rectangle: rotation about z (rad)
# radius = 16.0                      # cylinder: inner radius (m)
fill_height = 4.0                    # liquid depth (m)
density = 870.0                      # liquid density (kg/m^3)
position = [0.0, 0.0, -11.0]         # centre of the tank floor (m), z up from the waterline
damping_ratio = 0.01                 # modal damping of every sloshing mode (fraction)
# n_modes = 5                        # sloshing modes per direction

[[moorings]]                         # one table per line: a linear spring from the fairlead
fairlead = [17.5, 17.5, 0.0]         # (body axes, m) to the anchor (global, m)
anchor = [88.2, 88.2, 0.0]
stiffness = 1e5                      # N/m along the line
pretension = 1000.0                  # N
# tension_only = false               # true: the line goes slack instead of pushing

[[moorings]]
fairlead = [-17.5, 17.5, 0.0]
anchor = [-88.2, 88.2, 0.0]
stiffness = 1e5
pretension = 1000.0

[[moorings]]
fairlead = [-17.5, -17.5, 0.0]
anchor = [-88.2, -88.2, 0.0]
stiffness = 1e5
pretension = 1000.0

[[moorings]]
fairlead = [17.5, -17.5, 0.0]
anchor = [88.2, -88.2, 0.0]
stiffness = 1e5
pretension = 1000.0

[study]                              # what is computed (fost.study.StudyConfig)
periods = [5.0, 7.0, 9.0, 11.0, 13.0, 15.0]  # regular-wave periods (s)
# amplitude = 0.1                    # regular-wave amplitude (m)
# heading = 0.0                      # wave heading (rad)
# transient = 2000.0                 # start-up allowed before the RAO fit (s)
# dofs = ["Surge", "Heave", "Pitch"] # DOFs reported
# radiation = "convolution"          # or "state_space"

[study.decay]                        # free decays: DOF = initial displacement (m or rad)
Surge = 2.0
Heave = 0.5
Pitch = 0.035

[study.irregular]                    # JONSWAP sea (fost.study.IrregularSea)
hs = 2.0                             # significant height (m)
tp = 7.0                             # peak period (s)
# gamma = 3.3                        # peak enhancement
duration = 3600.0                    # statistics window per seed (s; default 3 h)
seeds = 3                            # realisations
# second_order = "auto"              # drift force: "auto", "newman", "qtf", "mean" or "none"
# wave_drift_damping = false         # Aranha's wave-drift damping on the drift runs
"""
