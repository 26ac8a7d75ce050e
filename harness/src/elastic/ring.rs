//! The thin elastic ring model of the big-end eye, as a modal compliance.
//!
//! The eye is a ring of mean radius `R_m = R + t/2` (bore radius `R`, radial
//! wall `t`), axial width `b`, Young's modulus `E`; cross-section area
//! `A = t b`, second moment `I = b t³/12`. A radial line load
//! `q(θ) = q₀ + Σ (a_n cos nθ + b_n sin nθ)` (N/m of the neutral axis)
//! deflects it radially by (Timoshenko's thin ring; inextensional bending
//! for `n ≥ 2`, hoop stretch for `n = 0`)
//!
//! ```text
//! w₀ = q₀ R_m² / (E A),      w_n = (a_n, b_n) R_m⁴ / (E I (n² − 1)²)   (n ≥ 2)
//! ```
//!
//! (the bending energy `E I/(2 R_m³) ∫ (w'' + w)² dθ` of `w = a cos nθ`
//! balanced against the work of the load). The order `n = 1` is a rigid
//! translation: the rod carries it, and the journal position absorbs it, so
//! it is left out. With the nodal forces `f_k` of the film grid,
//! `a_n = Σ f_k cos nθ_k / (π R_m)` and `q₀ = Σ f_k / (2π R_m)`, so the
//! ring is the modal compliance `C = Ψ Λ Ψᵀ` with shapes uniform along `z`,
//!
//! ```text
//! ψ = 1:               λ₀ = R_m / (2π E A)
//! ψ = cos nθ, sin nθ:  λ_n = R_m³ / (π E I (n² − 1)²),   n = 2 … n_max
//! ```
//!
//! Limits: a thin ring (`t ≪ R_m`; the error of thin-ring bending is of
//! order `(t/R_m)²`), no shear deformation (orders with a wavelength
//! `2π R_m / n` near `t` are too compliant: keep `n_max ≲ π R_m / t`), a
//! plane ring (no axial variation: the eye's width is one beam), and an
//! idealised support: the film load is balanced by a distributed `cos θ`,
//! `sin θ` reaction (the order the model leaves out), not by the shank at
//! one place. Good enough for the ovalisation of a big-end eye (orders 0,
//! 2, 3); an FE compliance (`elastic.model = "import"`) replaces it where
//! the rod's real stiffness distribution matters.

use bigend_kernel::grid::Grid;

/// A ring eye's data (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingEye {
    /// Bore radius `R`, m.
    pub radius: f64,
    /// Radial wall thickness `t`, m.
    pub thickness: f64,
    /// Axial width `b`, m.
    pub width: f64,
    /// Young's modulus `E`, Pa.
    pub modulus: f64,
    /// Highest order `n_max` kept (at least 2).
    pub orders: usize,
}

impl RingEye {
    /// The modal compliance on `grid` (module docs): shapes column-major
    /// (`N` per mode), values in m/N, `2 n_max − 1` modes.
    pub fn modes(&self, grid: &Grid<f64>) -> (Vec<f64>, Vec<f64>) {
        let n = grid.len();
        let r_m = self.radius + 0.5 * self.thickness;
        let area = self.thickness * self.width;
        let inertia = self.width * self.thickness.powi(3) / 12.0;
        let pi = core::f64::consts::PI;
        let mut shapes = Vec::with_capacity(n * (2 * self.orders - 1));
        let mut values = Vec::with_capacity(2 * self.orders - 1);
        shapes.resize(n, 1.0);
        values.push(r_m / (2.0 * pi * self.modulus * area));
        for order in 2..=self.orders {
            let k = (order * order - 1) as f64;
            let value = r_m.powi(3) / (pi * self.modulus * inertia * k * k);
            for trig in [f64::cos, f64::sin] {
                for i in 0..grid.n_theta() {
                    let v = trig(order as f64 * grid.theta(i));
                    shapes.extend(core::iter::repeat_n(v, grid.n_z()));
                }
                values.push(value);
            }
        }
        (shapes, values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bigend_kernel::elastic::Compliance;
    use bigend_kernel::grid::AxialBoundary;
    use bigend_kernel::memory::Memory;

    fn deflect(eye: &RingEye, grid: &Grid<f64>, pressure: &[f64]) -> Vec<f64> {
        let (shapes, values) = eye.modes(grid);
        let c = Compliance::Modal {
            shapes: &shapes,
            values: &values,
        };
        c.validate(grid.len()).unwrap();
        let mut out = vec![0.0; grid.len()];
        let mut reals = vec![0.0; c.memory().reals];
        c.deflect(
            grid,
            eye.radius,
            pressure,
            &mut out,
            Memory::new(&mut reals, &mut [], &mut []),
        )
        .unwrap();
        out
    }

    /// Uniform pressure: the thin-cylinder hoop expansion `p R R_m / (E t)`;
    /// `p cos 2θ`: the bending deflection `p (R/R_m) R_m⁴ / (9 E I / b)`.
    /// Both exact on the grid up to the trapezoidal rule over z (exact for
    /// a uniform field) and the discrete orthogonality of the Fourier modes
    /// (exact for orders below Nθ/2).
    #[test]
    fn hoop_and_ovalisation_match_the_ring_formulas() {
        let eye = RingEye {
            radius: 0.017,
            thickness: 0.006,
            width: 0.015,
            modulus: 210e9,
            orders: 8,
        };
        let grid = Grid::new(96, 5, eye.width / eye.radius, AxialBoundary::Ambient).unwrap();
        let p0 = 1e6;
        let r_m = eye.radius + 0.5 * eye.thickness;
        let uniform = deflect(&eye, &grid, &vec![p0; grid.len()]);
        let hoop = p0 * eye.radius * r_m / (eye.modulus * eye.thickness);
        for d in &uniform {
            assert!((d - hoop).abs() < 1e-12 * hoop, "{d} vs {hoop}");
        }
        let oval: Vec<f64> = (0..grid.len())
            .map(|k| p0 * (2.0 * grid.theta(k / grid.n_z())).cos())
            .collect();
        let w = deflect(&eye, &grid, &oval);
        let inertia = eye.width * eye.thickness.powi(3) / 12.0;
        // Line load a = p b (R/R_m) on the neutral axis.
        let a = p0 * eye.width * eye.radius / r_m;
        let w2 = a * r_m.powi(4) / (eye.modulus * inertia * 9.0);
        for i in 0..grid.n_theta() {
            let expect = w2 * (2.0 * grid.theta(i)).cos();
            let got = w[grid.index(i, 2)];
            assert!((got - expect).abs() < 1e-10 * w2, "{i}: {got} vs {expect}");
        }
        // A translation (order 1) is left to the journal position.
        let shift: Vec<f64> = (0..grid.len())
            .map(|k| p0 * grid.theta(k / grid.n_z()).cos())
            .collect();
        let moved = deflect(&eye, &grid, &shift);
        assert!(moved.iter().all(|d| d.abs() < 1e-12 * w2));
    }
}
