//! JSBSim's `FGLinearization` result, converted to SI.

use nalgebra::{DMatrix, DVector};

use super::units::linearization_unit;
use super::FdmError;

/// A linear state-space model of the aircraft at one operating point, from
/// JSBSim's `FGLinearization` (numerical Jacobians of the full nonlinear
/// model), in SI units.
///
/// # Formula
/// ```text
/// δẋ = A δx + B δu,   δy = C δx + D δu,   δx = x − x0, δu = u − u0
/// A_si = Sx A Sx⁻¹,  B_si = Sx B Su⁻¹,  C_si = Sy C Sx⁻¹,  D_si = Sy D Su⁻¹
/// ```
/// where `Sx`, `Su`, `Sy` are the diagonal unit factors (ft → m, rev/min →
/// rad/s, ...). JSBSim's state vector is Vt, α, θ, q, (propeller rpm per
/// engine), β, φ, p, ψ, r, latitude, longitude, altitude; the inputs are
/// throttle, aileron, elevator and rudder commands (normalised); the outputs
/// are the states.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// State matrix A (nx × nx).
    pub a: DMatrix<f64>,
    /// Input matrix B (nx × nu).
    pub b: DMatrix<f64>,
    /// Output matrix C (ny × nx).
    pub c: DMatrix<f64>,
    /// Feed-through matrix D (ny × nu).
    pub d: DMatrix<f64>,
    /// Operating-point state.
    pub x0: DVector<f64>,
    /// Operating-point input.
    pub u0: DVector<f64>,
    /// Operating-point output.
    pub y0: DVector<f64>,
    /// State names (JSBSim's: `"Vt"`, `"Alpha"`, ...).
    pub state_names: Vec<String>,
    /// SI unit of each state (`"m/s"`, `"rad"`, ...).
    pub state_units: Vec<String>,
    /// Input names (`"ThtlCmd"`, `"DaCmd"`, `"DeCmd"`, `"DrCmd"`).
    pub input_names: Vec<String>,
    /// SI unit of each input.
    pub input_units: Vec<String>,
    /// Output names.
    pub output_names: Vec<String>,
    /// SI unit of each output.
    pub output_units: Vec<String>,
}

impl Linearization {
    /// Index of a state by its JSBSim name (`"Alpha"`, `"Q"`, ...).
    pub fn state_index(&self, name: &str) -> Option<usize> {
        self.state_names.iter().position(|n| n == name)
    }

    /// Index of an input by its JSBSim name (`"DeCmd"`, ...).
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.input_names.iter().position(|n| n == name)
    }

    /// Index of an output by its JSBSim name.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.output_names.iter().position(|n| n == name)
    }

    pub(crate) fn all_finite(&self) -> bool {
        [&self.a, &self.b, &self.c, &self.d]
            .iter()
            .all(|m| m.iter().all(|v| v.is_finite()))
            && [&self.x0, &self.u0, &self.y0]
                .iter()
                .all(|v| v.iter().all(|x| x.is_finite()))
    }
}

/// The arrays as the shim hands them out (row-major, JSBSim units).
pub(crate) struct RawLinearization {
    pub nx: usize,
    pub nu: usize,
    pub ny: usize,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    pub d: Vec<f64>,
    pub x0: Vec<f64>,
    pub u0: Vec<f64>,
    pub y0: Vec<f64>,
    pub x_names: Vec<String>,
    pub x_units: Vec<String>,
    pub u_names: Vec<String>,
    pub u_units: Vec<String>,
    pub y_names: Vec<String>,
    pub y_units: Vec<String>,
}

fn factors(names: &[String], units: &[String]) -> Result<(Vec<f64>, Vec<String>), FdmError> {
    names
        .iter()
        .zip(units)
        .map(|(n, u)| {
            linearization_unit(u)
                .map(|(si, f)| (f, si.to_owned()))
                .ok_or_else(|| FdmError::LinearizationUnit {
                    name: n.clone(),
                    unit: u.clone(),
                })
        })
        .collect::<Result<Vec<_>, _>>()
        .map(|v| v.into_iter().unzip())
}

impl RawLinearization {
    /// Scales every array to SI (see [`Linearization`]'s formula).
    pub fn into_si(self) -> Result<Linearization, FdmError> {
        let (sx, x_si) = factors(&self.x_names, &self.x_units)?;
        let (su, u_si) = factors(&self.u_names, &self.u_units)?;
        let (sy, y_si) = factors(&self.y_names, &self.y_units)?;
        let scaled = |rows: usize, cols: usize, data: &[f64], sr: &[f64], sc: &[f64]| {
            DMatrix::from_fn(rows, cols, |i, j| data[i * cols + j] * sr[i] / sc[j])
        };
        let vector = |data: &[f64], s: &[f64]| {
            DVector::from_iterator(data.len(), data.iter().zip(s).map(|(v, f)| v * f))
        };
        Ok(Linearization {
            a: scaled(self.nx, self.nx, &self.a, &sx, &sx),
            b: scaled(self.nx, self.nu, &self.b, &sx, &su),
            c: scaled(self.ny, self.nx, &self.c, &sy, &sx),
            d: scaled(self.ny, self.nu, &self.d, &sy, &su),
            x0: vector(&self.x0, &sx),
            u0: vector(&self.u0, &su),
            y0: vector(&self.y0, &sy),
            state_names: self.x_names,
            state_units: x_si,
            input_names: self.u_names,
            input_units: u_si,
            output_names: self.y_names,
            output_units: y_si,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn similarity_scaling_keeps_eigenvalues() {
        // A 2-state (Vt in ft/s, Alt in ft) toy: scaling both by 0.3048 is a
        // similarity transform, so A is unchanged; B scales by 0.3048.
        let raw = RawLinearization {
            nx: 2,
            nu: 1,
            ny: 1,
            a: vec![-1.0, 2.0, 0.5, -3.0],
            b: vec![10.0, 0.0],
            c: vec![1.0, 0.0],
            d: vec![0.0],
            x0: vec![100.0, 1000.0],
            u0: vec![0.5],
            y0: vec![100.0],
            x_names: vec!["Vt".into(), "Alt".into()],
            x_units: vec!["ft/s".into(), "ft".into()],
            u_names: vec!["DeCmd".into()],
            u_units: vec!["norm".into()],
            y_names: vec!["Vt".into()],
            y_units: vec!["ft/s".into()],
        };
        let lin = raw.into_si().unwrap();
        // Same factor on both states: exact up to rounding (1e-15).
        approx::assert_relative_eq!(lin.a[(0, 1)], 2.0, max_relative = 1e-15);
        approx::assert_relative_eq!(lin.b[(0, 0)], 3.048, max_relative = 1e-15);
        approx::assert_relative_eq!(lin.x0[1], 304.8, max_relative = 1e-15);
        assert_eq!(lin.state_units, vec!["m/s", "m"]);
        assert_eq!(lin.state_index("Alt"), Some(1));
    }

    #[test]
    fn unknown_unit_is_an_error() {
        let raw = RawLinearization {
            nx: 1,
            nu: 0,
            ny: 0,
            a: vec![0.0],
            b: vec![],
            c: vec![],
            d: vec![],
            x0: vec![0.0],
            u0: vec![],
            y0: vec![],
            x_names: vec!["X".into()],
            x_units: vec!["furlong".into()],
            u_names: vec![],
            u_units: vec![],
            y_names: vec![],
            y_units: vec![],
        };
        assert!(matches!(
            raw.into_si(),
            Err(FdmError::LinearizationUnit { .. })
        ));
    }
}
