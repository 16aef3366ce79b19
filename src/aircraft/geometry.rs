//! Planform, mass and atmosphere of the flying wing of [Paper, sec. 3].
//!
//! The paper gives span 1.2 m, sweep 30 deg, length 0.45 m and mass about
//! 0.85 kg. Everything else here is a stated modelling choice, derived from
//! those four numbers where possible.
//!
//! ## References
//! - \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023, sec. 3.
//! - \[DATCOM\] USAF Stability and Control DATCOM, sec. 4.1.3.2 (Helmbold /
//!   Polhamus lift-curve slope of a swept wing).
//! - \[ISA\] ICAO Standard Atmosphere, troposphere (ISO 2533).

use serde::Serialize;

/// Standard gravity, m/s^2.
pub const G0_M_S2: f64 = 9.806_65;

/// Trapezoidal swept planform of the flying wing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Planform {
    /// Span, m ([Paper, sec. 3]: 1.2 m).
    pub span_m: f64,
    /// Leading-edge sweep, rad ([Paper, sec. 3]: 30 deg).
    pub sweep_le_rad: f64,
    /// Root chord, m (modelling choice).
    pub root_chord_m: f64,
    /// Tip chord, m: the paper's 0.45 m length minus the tip's leading-edge
    /// set-back `b/2 tan(sweep)` = 0.346 m.
    pub tip_chord_m: f64,
    /// Section lift-curve slope over 2 pi (low-Reynolds reflexed section).
    pub section_kappa: f64,
    /// Zero-lift drag coefficient (foam wing, pod, two motors, Re ~ 2e5).
    pub cd0: f64,
    /// Oswald efficiency.
    pub oswald_e: f64,
}

impl Default for Planform {
    fn default() -> Self {
        let span_m = 1.2;
        let sweep_le_rad = 30f64.to_radians();
        let length_m = 0.45;
        Self {
            span_m,
            sweep_le_rad,
            root_chord_m: 0.26,
            tip_chord_m: length_m - 0.5 * span_m * sweep_le_rad.tan(),
            section_kappa: 0.9,
            cd0: 0.025,
            oswald_e: 0.8,
        }
    }
}

impl Planform {
    /// Length from the root leading edge to the tip trailing edge, m:
    /// `b/2 tan(sweep) + ct` ([Paper, sec. 3]: 0.45 m).
    pub fn length_m(&self) -> f64 {
        0.5 * self.span_m * self.sweep_le_rad.tan() + self.tip_chord_m
    }
    /// Taper ratio `ct/cr`.
    pub fn taper(&self) -> f64 {
        self.tip_chord_m / self.root_chord_m
    }
    /// Wing area, m^2: `S = b (cr + ct) / 2`.
    pub fn area_m2(&self) -> f64 {
        self.span_m * (self.root_chord_m + self.tip_chord_m) / 2.0
    }
    /// Aspect ratio `b^2 / S`.
    pub fn aspect_ratio(&self) -> f64 {
        self.span_m * self.span_m / self.area_m2()
    }
    /// Mean aerodynamic chord, m: `2/3 cr (1 + l + l^2)/(1 + l)`.
    pub fn mac_m(&self) -> f64 {
        let l = self.taper();
        2.0 / 3.0 * self.root_chord_m * (1.0 + l + l * l) / (1.0 + l)
    }
    /// Spanwise station of the MAC, m: `b/6 (1 + 2 l)/(1 + l)`.
    pub fn mac_y_m(&self) -> f64 {
        let l = self.taper();
        self.span_m / 6.0 * (1.0 + 2.0 * l) / (1.0 + l)
    }
    /// Leading edge of the MAC behind the root leading edge, m.
    pub fn mac_x_le_m(&self) -> f64 {
        self.mac_y_m() * self.sweep_le_rad.tan()
    }
    /// Wing-alone neutral point (quarter MAC) behind the root leading edge, m.
    pub fn neutral_point_x_m(&self) -> f64 {
        self.mac_x_le_m() + 0.25 * self.mac_m()
    }
    /// Induced-drag factor `k = 1/(pi A e)`.
    pub fn induced_drag_factor(&self) -> f64 {
        1.0 / (std::f64::consts::PI * self.aspect_ratio() * self.oswald_e)
    }
    /// Lift-curve slope, per rad (incompressible DATCOM/Helmbold).
    ///
    /// # Formula
    /// ```text
    /// tan L_c/2 = tan L_LE - (2/A) (1 - l)/(1 + l)
    /// CL_a = 2 pi A / (2 + sqrt(A^2/k^2 (1 + tan^2 L_c/2) + 4))
    /// ```
    pub fn lift_slope_per_rad(&self) -> f64 {
        let a = self.aspect_ratio();
        let l = self.taper();
        let tan_half = self.sweep_le_rad.tan() - (2.0 / a) * (1.0 - l) / (1.0 + l);
        let k = self.section_kappa;
        2.0 * std::f64::consts::PI * a
            / (2.0 + (a * a / (k * k) * (1.0 + tan_half * tan_half) + 4.0).sqrt())
    }
}

/// ISA density at an altitude, kg/m^3 (\[ISA\]): the troposphere to
/// 11 km, the isothermal stratosphere to 20 km, the stratosphere's first
/// warming layer (+1 K/km) to 32 km ([`ISA_TOP_M`]); the altitude is taken
/// as geopotential above 11 km.
///
/// # Formula
/// ```text
/// h <= 11 km:  rho = 1.225 (1 - 2.25577e-5 h)^4.2559
/// h <= 20 km:  rho = rho(11 km) exp(-g0 (h - 11000) / (R 216.65))
/// h <= 32 km:  rho = rho(20 km) (T / 216.65)^-(1 + g0 / (R 0.001)),  T = 216.65 + 0.001 (h - 20000)
/// ```
pub fn isa_density_kg_m3(altitude_m: f64) -> f64 {
    const R: f64 = 287.052_87;
    let tropo = |h: f64| 1.225 * (1.0 - 2.255_77e-5 * h).powf(4.2559);
    if altitude_m <= 11_000.0 {
        return tropo(altitude_m);
    }
    let strato = |h: f64| tropo(11_000.0) * (-G0_M_S2 * (h - 11_000.0) / (R * 216.65)).exp();
    if altitude_m <= 20_000.0 {
        return strato(altitude_m);
    }
    let t = 216.65 + 0.001 * (altitude_m - 20_000.0);
    strato(20_000.0) * (t / 216.65).powf(-(1.0 + G0_M_S2 / (R * 0.001)))
}

/// The top of the atmosphere [`isa_density_kg_m3`] covers, m.
pub const ISA_TOP_M: f64 = 32_000.0;

#[cfg(test)]
mod tests {
    use super::isa_density_kg_m3;

    /// The ISA's densities at geopotential altitudes (ICAO Doc 7488 /
    /// ISO 2533): 0.36392 kg/m^3 at 11 km, 0.19367 at 15 km, 0.088035 at
    /// 20 km, 0.039466 at 25 km, 0.013225 at 32 km; and no step where the
    /// layers meet.
    #[test]
    fn isa_density_follows_the_table_through_the_stratosphere() {
        for (h, rho) in [
            (11_000.0, 0.36392),
            (15_000.0, 0.19367),
            (20_000.0, 0.088035),
            (25_000.0, 0.039466),
            (32_000.0, 0.013225),
        ] {
            let r = isa_density_kg_m3(h);
            // The troposphere's geometric-altitude fit is 4e-4 off the
            // table at 11 km; the layers above inherit it.
            assert!((r / rho - 1.0).abs() < 1e-3, "{h} m: {r} against {rho}");
        }
        for h in [11_000.0, 20_000.0] {
            let (below, above) = (isa_density_kg_m3(h - 1e-6), isa_density_kg_m3(h + 1e-6));
            assert!(
                (below / above - 1.0).abs() < 1e-9,
                "{h} m: {below} / {above}"
            );
        }
    }
}
