//! Moving a tank's liquid load from its own frame (origin O_t at the bottom centre, axes along
//! the tank) to the hull's reference point and axes, and the loads of the liquid's weight.
//!
//! Small rigid motions: the tank frame's motion is x_t = P x with
//! `P = [[R^T, -R^T [r]x], [0, R^T]]` (r = O_t - reference point, R the tank's heading rotation),
//! so inertia and coupling terms transform as P^T a P and loads as P^T f (virtual work). The
//! weight is the exception: its linear moment comes from the lever arm of a constant force and is
//! written about the reference point directly (WAMIT User Manual, sect. 3.1: C44 = C55 = -m g z_G,
//! C46 = m g x_G, C56 = m g y_G for the mass terms).

use crate::error::{FostError, Result};
use ndarray::{Array1, Array2};

/// Where a tank sits in the hull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Centre of the tank bottom in the hull's axes (m).
    pub position: [f64; 3],
    /// Rotation of the tank's x' axis from the hull's x axis about z (rad).
    pub heading: f64,
    /// The hull's reference point (m): rotations and moments are about it.
    pub reference_point: [f64; 3],
}

impl Placement {
    /// Validate the numbers.
    pub fn check(&self) -> Result<()> {
        let all = self.position.iter().chain(self.reference_point.iter()).chain(std::iter::once(&self.heading));
        if all.clone().any(|v| !v.is_finite()) {
            return Err(FostError::input("position", "position, heading and reference_point must be finite"));
        }
        Ok(())
    }

    fn rotation(&self) -> [[f64; 3]; 3] {
        let (s, c) = self.heading.sin_cos();
        [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    }

    fn lever(&self) -> [f64; 3] {
        [
            self.position[0] - self.reference_point[0],
            self.position[1] - self.reference_point[1],
            self.position[2] - self.reference_point[2],
        ]
    }

    /// The 6x6 map P from hull motions (about the reference point, hull axes) to the motions of
    /// the tank frame (about O_t, tank axes).
    pub fn transform(&self) -> Array2<f64> {
        let r = self.rotation();
        let [x, y, z] = self.lever();
        let cross = [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]];
        let mut p = Array2::zeros((6, 6));
        for i in 0..3 {
            for j in 0..3 {
                let rt = r[j][i];
                p[[i, j]] = rt;
                p[[3 + i, 3 + j]] = rt;
                // -R^T [r]x
                p[[i, 3 + j]] = -(0..3).map(|k| r[k][i] * cross[k][j]).sum::<f64>();
            }
        }
        p
    }

    /// Express a local 6x6 inertia-like matrix about the reference point: P^T a P.
    pub fn to_hull(&self, local: &Array2<f64>) -> Array2<f64> {
        let p = self.transform();
        p.t().dot(local).dot(&p)
    }

    /// Express a local generalised load vector (6) at the reference point: P^T f.
    pub fn load_to_hull(&self, local: &Array1<f64>) -> Array1<f64> {
        self.transform().t().dot(local)
    }

    /// Rotate a couple-only 3x3 restoring (roll, pitch, yaw block in tank axes) into hull axes:
    /// R c R^T, returned as a 6x6 with only the rotation block filled.
    pub fn couple_to_hull(&self, local: [[f64; 3]; 3]) -> Array2<f64> {
        let r = self.rotation();
        let mut out = Array2::zeros((6, 6));
        for i in 0..3 {
            for j in 0..3 {
                out[[3 + i, 3 + j]] =
                    (0..3).map(|k| (0..3).map(|l| r[i][k] * local[k][l] * r[j][l]).sum::<f64>()).sum::<f64>();
            }
        }
        out
    }

    /// Centre of gravity of the liquid at rest, relative to the reference point (hull axes).
    pub fn centre_of_gravity(&self, fill_height: f64) -> [f64; 3] {
        let [x, y, z] = self.lever();
        [x, y, z + 0.5 * fill_height]
    }
}

/// Linear restoring of a weight m g at `cg` (relative to the reference point): the mass terms of
/// WAMIT's hydrostatic matrix (User Manual, sect. 3.1).
pub fn weight_stiffness(mass: f64, g: f64, cg: [f64; 3]) -> Array2<f64> {
    let mut c = Array2::zeros((6, 6));
    let w = mass * g;
    c[[3, 3]] = -w * cg[2];
    c[[4, 4]] = -w * cg[2];
    c[[3, 5]] = w * cg[0];
    c[[4, 5]] = w * cg[1];
    c
}

/// 6x6 rigid-body mass matrix about O_t in tank axes of a mass m with CG at height zg on the axis
/// and principal inertias `inertia` (roll, pitch, yaw about O_t); the same layout serves the
/// rigid-lid liquid (with its Stokes-Joukowski inertias).
pub fn axial_inertia(mass: f64, zg: f64, inertia: [f64; 3]) -> Array2<f64> {
    let mut a = Array2::zeros((6, 6));
    for i in 0..3 {
        a[[i, i]] = mass;
        a[[3 + i, 3 + i]] = inertia[i];
    }
    // Surge-pitch +m zg, sway-roll -m zg (x = theta z, y = -phi z).
    a[[0, 4]] = mass * zg;
    a[[4, 0]] = mass * zg;
    a[[1, 3]] = -mass * zg;
    a[[3, 1]] = -mass * zg;
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point mass at r: the textbook rigid-body mass matrix about the origin.
    #[test]
    fn point_mass_moves_to_the_reference_point() {
        let pl = Placement { position: [3.0, -2.0, 1.5], heading: 0.7, reference_point: [0.5, 0.5, -1.0] };
        let local = axial_inertia(2.0, 0.0, [0.0; 3]);
        let a = pl.to_hull(&local);
        let (x, y, z) = (2.5, -2.5, 2.5);
        let m = 2.0;
        let expect = [
            [m, 0.0, 0.0, 0.0, m * z, -m * y],
            [0.0, m, 0.0, -m * z, 0.0, m * x],
            [0.0, 0.0, m, m * y, -m * x, 0.0],
            [0.0, -m * z, m * y, m * (y * y + z * z), -m * x * y, -m * x * z],
            [m * z, 0.0, -m * x, -m * x * y, m * (x * x + z * z), -m * y * z],
            [-m * y, m * x, 0.0, -m * x * z, -m * y * z, m * (x * x + y * y)],
        ];
        for i in 0..6 {
            for j in 0..6 {
                assert!((a[[i, j]] - expect[i][j]).abs() < 1e-12, "[{i},{j}] {} vs {}", a[[i, j]], expect[i][j]);
            }
        }
    }

    #[test]
    fn heading_rotates_a_couple() {
        let pl = Placement { position: [0.0; 3], heading: std::f64::consts::FRAC_PI_2, reference_point: [0.0; 3] };
        let c = pl.couple_to_hull([[1.0, 0.0, 0.0], [0.0, 5.0, 0.0], [0.0, 0.0, 0.0]]);
        // The tank's x' is the hull's y: its pitch stiffness (about y') becomes roll.
        assert!((c[[3, 3]] - 5.0).abs() < 1e-12 && (c[[4, 4]] - 1.0).abs() < 1e-12);
    }
}
