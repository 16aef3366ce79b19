//! JSBSim's unit suffixes and their conversion to SI.
//!
//! JSBSim names carry their unit as the last `-suffix` of the property name
//! (`velocities/u-fps`, `inertia/ixx-slugs_ft2`, `aero/qbar-psf`). This is the
//! one place in the crate that knows feet, slugs and pounds.
//!
//! Exact factors: 1 ft = 0.3048 m; 1 lbf = 4.4482216152605 N (the international
//! avoirdupois pound times standard gravity 9.80665 m/s^2); 1 slug =
//! 1 lbf s^2/ft; 1 kt = 1852/3600 m/s; 1 R = 5/9 K.

/// Metres per foot (exact, international foot).
pub const M_PER_FT: f64 = 0.3048;
/// Newtons per pound-force (exact).
pub const N_PER_LBF: f64 = 4.448_221_615_260_5;
/// Kilograms per slug (= lbf s^2 / ft).
pub const KG_PER_SLUG: f64 = N_PER_LBF / M_PER_FT;
/// Metres per second per knot (exact).
pub const M_S_PER_KT: f64 = 1852.0 / 3600.0;

/// A JSBSim unit suffix and the factor that turns it into SI (`si = factor * jsbsim`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// The JSBSim suffix, e.g. `"fps"` (empty for dimensionless properties).
    pub suffix: &'static str,
    /// The SI unit the value is handed out in, e.g. `"m/s"`.
    pub si: &'static str,
    /// Multiply a JSBSim value by this to get SI.
    pub factor: f64,
}

impl Unit {
    /// A dimensionless (or already SI) property: factor 1.
    pub const NONE: Unit = Unit {
        suffix: "",
        si: "1",
        factor: 1.0,
    };
}

/// The suffix table. Suffixes already in SI (`rad`, `rad_sec`, `norm`, `sec`,
/// `meters`, `N`, ...) have factor 1.
const TABLE: &[(&str, &str, f64)] = &[
    // Length, area.
    ("ft", "m", M_PER_FT),
    ("feet", "m", M_PER_FT),
    ("in", "m", 0.0254),
    ("sqft", "m^2", M_PER_FT * M_PER_FT),
    ("ft2", "m^2", M_PER_FT * M_PER_FT),
    ("m", "m", 1.0),
    ("meters", "m", 1.0),
    ("km", "m", 1000.0),
    ("nm", "m", 1852.0),
    // Speed, acceleration.
    ("fps", "m/s", M_PER_FT),
    ("ft_sec", "m/s", M_PER_FT),
    ("ft_s", "m/s", M_PER_FT),
    ("fpm", "m/s", M_PER_FT / 60.0),
    ("kts", "m/s", M_S_PER_KT),
    ("kt", "m/s", M_S_PER_KT),
    ("mph", "m/s", 0.447_04),
    ("mps", "m/s", 1.0),
    ("m_sec", "m/s", 1.0),
    ("ft_sec2", "m/s^2", M_PER_FT),
    ("fps2", "m/s^2", M_PER_FT),
    ("ft_s2", "m/s^2", M_PER_FT),
    ("m_sec2", "m/s^2", 1.0),
    // Angles, rates.
    ("rad", "rad", 1.0),
    ("rad_sec", "rad/s", 1.0),
    ("rad_sec2", "rad/s^2", 1.0),
    ("rps", "rad/s", 1.0),
    ("deg", "rad", std::f64::consts::PI / 180.0),
    ("deg_sec", "rad/s", std::f64::consts::PI / 180.0),
    ("deg_sec2", "rad/s^2", std::f64::consts::PI / 180.0),
    ("rpm", "rad/s", 2.0 * std::f64::consts::PI / 60.0),
    // Mass, inertia, density.
    ("slugs", "kg", KG_PER_SLUG),
    ("slug", "kg", KG_PER_SLUG),
    ("kg", "kg", 1.0),
    ("slug_ft2", "kg m^2", KG_PER_SLUG * M_PER_FT * M_PER_FT),
    ("slugs_ft2", "kg m^2", KG_PER_SLUG * M_PER_FT * M_PER_FT),
    (
        "slug_ft3",
        "kg/m^3",
        KG_PER_SLUG / (M_PER_FT * M_PER_FT * M_PER_FT),
    ),
    (
        "slugs_ft3",
        "kg/m^3",
        KG_PER_SLUG / (M_PER_FT * M_PER_FT * M_PER_FT),
    ),
    ("slugs_sec", "kg/s", KG_PER_SLUG),
    // Force, moment, pressure.
    ("lbs", "N", N_PER_LBF),
    ("lbf", "N", N_PER_LBF),
    ("N", "N", 1.0),
    ("lbsft", "N m", N_PER_LBF * M_PER_FT),
    ("lbs_ft", "N m", N_PER_LBF * M_PER_FT),
    ("ftlbs", "N m", N_PER_LBF * M_PER_FT),
    ("psf", "Pa", N_PER_LBF / (M_PER_FT * M_PER_FT)),
    ("lbs_ft2", "Pa", N_PER_LBF / (M_PER_FT * M_PER_FT)),
    ("psi", "Pa", N_PER_LBF / (0.0254 * 0.0254)),
    ("pa", "Pa", 1.0),
    ("Pa", "Pa", 1.0),
    // Temperature (Rankine to kelvin is a pure scale).
    ("R", "K", 5.0 / 9.0),
    ("K", "K", 1.0),
    // Time and plain numbers.
    ("sec", "s", 1.0),
    ("s", "s", 1.0),
    ("hz", "Hz", 1.0),
    ("norm", "1", 1.0),
    ("pct", "1", 1.0),
];

/// Pieces of a suffix that mean an imperial or degree unit: a suffix that
/// contains one of these but is not in the table is refused rather than
/// silently handed out in feet or degrees.
const SUSPICIOUS: &[&str] = &[
    "ft", "fps", "lb", "slug", "psf", "psi", "kts", "deg", "fpm", "mph", "inch", "inhg", "gal",
];

/// The unit of a JSBSim property name, from its last `-suffix`.
///
/// A trailing index (`[0]`) is ignored. A name without a hyphen in its last
/// path segment, or with a suffix that is not a unit (`propulsion/set-running`),
/// is dimensionless.
///
/// # Errors
/// Returns the suffix when it looks like an imperial or degree unit that the
/// table does not know (so that feet never reach the caller unconverted).
pub fn unit_of(name: &str) -> Result<Unit, String> {
    let last = name.rsplit('/').next().unwrap_or(name);
    let last = match last.find('[') {
        Some(i) => &last[..i],
        None => last,
    };
    let Some(pos) = last.rfind('-') else {
        return Ok(Unit::NONE);
    };
    let suffix = &last[pos + 1..];
    if let Some(&(s, si, factor)) = TABLE.iter().find(|(s, _, _)| *s == suffix) {
        return Ok(Unit {
            suffix: s,
            si,
            factor,
        });
    }
    let lower = suffix.to_ascii_lowercase();
    if SUSPICIOUS.iter().any(|p| lower.contains(p)) {
        return Err(suffix.to_owned());
    }
    Ok(Unit::NONE)
}

/// Factor from a unit string of `FGLinearization` (`"ft/s"`, `"rad"`,
/// `"rev/min"`, `"norm"`, ...) to SI, with the SI unit name.
pub(crate) fn linearization_unit(unit: &str) -> Option<(&'static str, f64)> {
    Some(match unit {
        "ft/s" | "feet/s" => ("m/s", M_PER_FT),
        "ft/s^2" => ("m/s^2", M_PER_FT),
        "ft" => ("m", M_PER_FT),
        "rad" => ("rad", 1.0),
        "rad/s" => ("rad/s", 1.0),
        "deg" => ("rad", std::f64::consts::PI / 180.0),
        "rev/min" => ("rad/s", 2.0 * std::f64::consts::PI / 60.0),
        "norm" => ("1", 1.0),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn suffixes_convert_to_si() {
        // Exact definitions; 1e-15 relative is rounding only.
        let u = unit_of("velocities/u-fps").unwrap();
        assert_relative_eq!(u.factor, 0.3048, max_relative = 1e-15);
        assert_eq!(u.si, "m/s");
        assert_relative_eq!(
            unit_of("attitude/theta-deg").unwrap().factor,
            std::f64::consts::PI / 180.0,
            max_relative = 1e-15
        );
        assert_eq!(unit_of("aero/alpha-rad").unwrap().factor, 1.0);
        assert_eq!(unit_of("velocities/q-rad_sec").unwrap().factor, 1.0);
        assert_eq!(unit_of("fcs/elevator-cmd-norm").unwrap().factor, 1.0);
        // 1 slug ft^2 = 1.3558179483314004 kg m^2 (NIST SP 811 table).
        assert_relative_eq!(
            unit_of("inertia/iyy-slugs_ft2").unwrap().factor,
            1.355_817_948_331_400_4,
            max_relative = 1e-12
        );
        // 1 psf = 47.880258980335843 Pa (NIST SP 811).
        assert_relative_eq!(
            unit_of("aero/qbar-psf").unwrap().factor,
            47.880_258_980_335_84,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            unit_of("propulsion/engine[0]/thrust-lbs").unwrap().factor,
            4.448_221_615_260_5,
            max_relative = 1e-15
        );
        // 1 slug = 14.593902937206364 kg (NIST SP 811).
        assert_relative_eq!(KG_PER_SLUG, 14.593_902_937_206_364, max_relative = 1e-12);
    }

    #[test]
    fn indices_and_plain_names() {
        assert_eq!(unit_of("fcs/throttle-cmd-norm[0]").unwrap().suffix, "norm");
        assert_eq!(unit_of("velocities/mach").unwrap(), Unit::NONE);
        assert_eq!(unit_of("propulsion/set-running").unwrap(), Unit::NONE);
        assert_eq!(unit_of("simulation/sim-time-sec").unwrap().si, "s");
    }

    #[test]
    fn unknown_imperial_suffix_is_refused() {
        assert_eq!(unit_of("x/y-ft_min3"), Err("ft_min3".to_owned()));
        assert_eq!(unit_of("x/temp-degF"), Err("degF".to_owned()));
    }
}
