//! The cruise point of every fixed-wing aircraft of JSBSim 1.3.3's
//! catalogue, and why each other catalogue entry is not one: the data the
//! catalogue coverage (`scripts/catalogue-coverage.sh`,
//! `results/catalogue-coverage.md`) and its CI classes fly.
//!
//! # Where a point comes from ([`CruisePoint::source`])
//! The aircraft's own files where they state a cruise (an initialisation
//! file, a note in the model); else the vehicle the project ships for it
//! (`vehicles/`); else the type's published cruise speed and altitude
//! (manufacturer figures as summarised in the standard references), a Mach
//! number converted to true airspeed in the ISA atmosphere at the altitude.
//! Speeds are true airspeeds, as the trim sets them (`ic/vt-fps`).
//!
//! # Envelope ([`CruisePoint::envelope_m_s`])
//! The catalogue's files do not state a speed envelope the harness can
//! read, so a coverage vehicle's envelope is the rule
//! [`ENVELOPE_FRACTION`] of its cruise speed: its edges are where the
//! coverage's edge rows fly.

use serde::Serialize;

/// The kind of aircraft an entry is (the catalogue's classes in CI: a
/// glider, an airliner, a jet at high speed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CatalogueClass {
    /// Piston or turboprop light aircraft and trainers.
    Light,
    /// Airliners, business jets and military transports.
    Transport,
    /// Jet fighters and jet trainers.
    Jet,
    /// Aircraft before 1930.
    Historic,
    /// Rocket-powered and supersonic research aircraft, supersonic
    /// transports, and the Shuttle's entry glide.
    Research,
    /// Sailplanes (no engine: a steady glide).
    Glider,
}

impl CatalogueClass {
    /// The kebab-case name (as in the coverage table).
    pub fn id(self) -> &'static str {
        match self {
            Self::Light => "light",
            Self::Transport => "transport",
            Self::Jet => "jet",
            Self::Historic => "historic",
            Self::Research => "research",
            Self::Glider => "glider",
        }
    }
}

/// One catalogue aircraft at its cruise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CruisePoint {
    /// The catalogue model (folder and file name).
    pub model: &'static str,
    /// Its kind.
    pub class: CatalogueClass,
    /// True airspeed, m/s.
    pub speed_m_s: f64,
    /// Altitude above sea level, m.
    pub altitude_m: f64,
    /// Where the point comes from (module docs).
    pub source: &'static str,
}

/// A coverage vehicle's envelope as fractions of its cruise speed (module
/// docs).
pub const ENVELOPE_FRACTION: (f64, f64) = (0.75, 1.15);

impl CruisePoint {
    /// The speed envelope of the coverage vehicle, m/s ([`ENVELOPE_FRACTION`]).
    pub fn envelope_m_s(&self) -> (f64, f64) {
        (
            ENVELOPE_FRACTION.0 * self.speed_m_s,
            ENVELOPE_FRACTION.1 * self.speed_m_s,
        )
    }

    /// The coverage vehicle's file: the aircraft at `speed_m_s` (its cruise
    /// or an edge of its envelope) and its altitude; no `[model]` (the
    /// model is derived from the aircraft).
    pub fn vehicle_toml(&self, speed_m_s: f64) -> String {
        let (lo, hi) = self.envelope_m_s();
        format!(
            "# JSBSim's {} of its 1.3.3 catalogue ({}), cruise from {}.\n\
             name = \"{}\"\n\n[aircraft]\njsbsim = \"{}\"\n\n[flight]\n\
             speed_m_s = {speed_m_s:?}\nenvelope_m_s = [{lo:?}, {hi:?}]\naltitude_m = {:?}\n",
            self.model,
            self.class.id(),
            self.source,
            self.model.to_lowercase(),
            self.model,
            self.altitude_m
        )
    }

    /// The entry of `model`, if it is one.
    pub fn of(model: &str) -> Option<&'static CruisePoint> {
        CRUISE_POINTS.iter().find(|p| p.model == model)
    }
}

const fn point(
    model: &'static str,
    class: CatalogueClass,
    speed_m_s: f64,
    altitude_m: f64,
    source: &'static str,
) -> CruisePoint {
    CruisePoint {
        model,
        class,
        speed_m_s,
        altitude_m,
        source,
    }
}

use CatalogueClass::{Glider, Historic, Jet, Light, Research, Transport};

/// Every fixed-wing aircraft of JSBSim 1.3.3's catalogue at its cruise
/// (module docs). A test holds this table and [`NOT_FIXED_WING`] to the
/// catalogue's folders: every folder is in exactly one of them.
pub const CRUISE_POINTS: &[CruisePoint] = &[
    point(
        "737",
        Transport,
        228.6,
        9144.0,
        "aircraft/737/cruise_init.xml (750 ft/s at 30000 ft)",
    ),
    point(
        "787-8",
        Transport,
        252.1,
        10668.0,
        "published: Mach 0.85 at 35000 ft",
    ),
    point(
        "A320",
        Transport,
        230.2,
        11278.0,
        "published: Mach 0.78 at 37000 ft",
    ),
    point("A4", Jet, 221.2, 6096.0, "published: 430 kt at 20000 ft"),
    point(
        "B17",
        Transport,
        81.4,
        7620.0,
        "published: 182 mph at 25000 ft",
    ),
    point(
        "B747",
        Transport,
        252.1,
        10668.0,
        "published: Mach 0.85 at 35000 ft",
    ),
    point(
        "Boeing314",
        Transport,
        82.3,
        3353.0,
        "aircraft/Boeing314/Boeing314.xml notes (Vcruise 184 mph at 11000 ft)",
    ),
    point(
        "C130",
        Transport,
        150.2,
        6096.0,
        "published: 292 kt at 20000 ft",
    ),
    point(
        "Camel",
        Historic,
        51.4,
        1981.0,
        "aircraft/Camel/Camel.xml notes (115 mph at 6500 ft)",
    ),
    point(
        "Concorde",
        Research,
        596.0,
        16764.0,
        "published: Mach 2.02 at 55000 ft",
    ),
    point("DHC6", Light, 70.0, 2000.0, "vehicles/dhc6.toml"),
    point("F4N", Jet, 260.3, 10668.0, "published: 506 kt at 35000 ft"),
    point("F80C", Jet, 183.3, 7620.0, "published: 410 mph at 25000 ft"),
    point("J3Cub", Light, 33.5, 1000.0, "published: 75 mph"),
    point(
        "L17",
        Light,
        67.1,
        1524.0,
        "published (Navion): 150 mph at 5000 ft",
    ),
    point(
        "L410",
        Transport,
        101.4,
        3000.0,
        "published: 365 km/h at 3000 m",
    ),
    point(
        "MD11",
        Transport,
        246.1,
        10668.0,
        "published: Mach 0.83 at 35000 ft",
    ),
    point(
        "OV10",
        Light,
        99.7,
        3048.0,
        "published: 223 mph at 10000 ft",
    ),
    point(
        "SGS",
        Glider,
        22.0,
        1000.0,
        "published (Schweizer sailplanes): best glide about 43 kt",
    ),
    point(
        "Short_S23",
        Transport,
        96.0,
        1676.0,
        "aircraft/Short_S23/reset02.xml (172 kt indicated at 5500 ft)",
    ),
    point(
        "Shuttle",
        Research,
        609.6,
        24384.0,
        "aircraft/Shuttle/reset00.xml (2000 ft/s at 80000 ft, entry glide)",
    ),
    point("T37", Jet, 110.0, 3000.0, "vehicles/t37.toml"),
    point("T38", Jet, 242.5, 9144.0, "published: Mach 0.8 at 30000 ft"),
    point(
        "X15",
        Research,
        228.6,
        12192.0,
        "aircraft/X15/reset01.xml (750 ft/s at 40000 ft)",
    ),
    point(
        "XB-70",
        Research,
        885.2,
        21336.0,
        "aircraft/XB-70/XB-70.xml notes (Mach 3 at 70000 ft)",
    ),
    point(
        "c172p",
        Light,
        47.7,
        610.0,
        "aircraft/c172p/reset01.xml (90 kt calibrated at 2000 ft)",
    ),
    point(
        "c172r",
        Light,
        47.7,
        610.0,
        "aircraft/c172r/reset01.xml (90 kt calibrated at 2000 ft)",
    ),
    point("c172x", Light, 50.0, 1000.0, "vehicles/c172x.toml"),
    point("c182", Light, 60.0, 1500.0, "vehicles/c182.toml"),
    point("c310", Light, 97.7, 2286.0, "published: 190 kt at 7500 ft"),
    point(
        "dr1",
        Historic,
        45.0,
        1000.0,
        "published: maximum 185 km/h (51 m/s), cruise taken as 45 m/s",
    ),
    point("f104", Jet, 262.4, 10668.0, "published: 510 kt at 35000 ft"),
    point(
        "f15",
        Jet,
        266.9,
        10668.0,
        "published: Mach 0.9 at 35000 ft",
    ),
    point("f16", Jet, 242.5, 9144.0, "published: Mach 0.8 at 30000 ft"),
    point(
        "f22",
        Jet,
        266.9,
        10668.0,
        "published: Mach 0.9 at 35000 ft (subsonic cruise)",
    ),
    point(
        "fokker100",
        Transport,
        213.5,
        10668.0,
        "published: Mach 0.72 at 35000 ft",
    ),
    point(
        "fokker50",
        Transport,
        145.1,
        6096.0,
        "published: 282 kt at 20000 ft",
    ),
    point(
        "global5000",
        Transport,
        250.8,
        12497.0,
        "published: Mach 0.85 at 41000 ft",
    ),
    point(
        "minisgs",
        Glider,
        6.1,
        1000.0,
        "aircraft/minisgs/minisgs.xml: a model glider (\"Model SGS glider\", 11.07 lb, \
         42.23 ft^2 of wing): the speed of a lift coefficient of 0.6 at its weight at 1000 m \
         (a full-size sailplane's 43 kt is a dive for it: a 13 deg glide)",
    ),
    point(
        "p51d",
        Jet,
        161.8,
        4572.0,
        "published: 362 mph at 15000 ft (a piston fighter)",
    ),
    point("pa28", Light, 63.8, 1524.0, "published: 124 kt at 5000 ft"),
    point(
        "pc7",
        Light,
        114.4,
        6096.0,
        "published: 412 km/h at 20000 ft",
    ),
    point(
        "pogo-jsbsim",
        Research,
        152.4,
        1219.0,
        "aircraft/pogo-jsbsim/reset01.xml (500 ft/s at 4000 ft)",
    ),
    point(
        "sgs126",
        Glider,
        24.0,
        1000.0,
        "published (SGS 1-26): best glide at about 47 kt",
    ),
    point(
        "sgs233",
        Glider,
        20.0,
        1000.0,
        "published (SGS 2-33): best glide at about 39 kt",
    ),
    point("t6texan2", Light, 90.0, 2000.0, "vehicles/t6texan2.toml"),
    point(
        "wrightFlyer1903",
        Historic,
        13.4,
        100.0,
        "published: about 30 mph airspeed",
    ),
    point(
        "x24b",
        Research,
        182.9,
        13716.0,
        "aircraft/x24b/reset00.xml (600 ft/s at 45000 ft)",
    ),
];

/// The catalogue's entries that are not fixed-wing aircraft, and what each
/// is.
pub const NOT_FIXED_WING: &[(&str, &str)] = &[
    ("F450", "a quadcopter (rotors, no wing)"),
    ("J246", "a launch vehicle (rocket stack)"),
    (
        "Pterosaur",
        "an animal model (flapping flight, a dummy engine)",
    ),
    ("Submarine_Scout", "an airship"),
    ("ZLT-NT", "an airship"),
    ("ah1s", "a helicopter"),
    ("ball", "a test ball (no control surfaces)"),
    ("ballx", "a test ball (no control surfaces)"),
    ("blank", "an empty model"),
    ("mk82", "a bomb"),
    ("paraglider", "a parafoil under a pilot (no elevator)"),
    ("weather-balloon", "a balloon"),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_name_every_catalogue_folder_once() {
        let Ok(root) = crate::aircraft::catalogue::catalogue_root() else {
            // No catalogue (a binary moved away from its build): nothing to
            // hold the tables to. CI always has it.
            assert!(
                std::env::var("CI").is_err(),
                "CI runs without JSBSim's catalogue"
            );
            return;
        };
        let mut folders: Vec<String> = std::fs::read_dir(root.join("aircraft"))
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.path().is_dir())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        folders.sort();
        let mut named: Vec<String> = CRUISE_POINTS
            .iter()
            .map(|p| p.model.to_owned())
            .chain(NOT_FIXED_WING.iter().map(|(m, _)| (*m).to_owned()))
            .collect();
        named.sort();
        assert_eq!(folders, named);
        for p in CRUISE_POINTS {
            // The slowest is the minisgs model glider's 6.1 m/s.
            assert!(p.speed_m_s > 5.0 && p.speed_m_s < 1000.0, "{}", p.model);
            assert!(p.altitude_m >= 0.0 && p.altitude_m < 30000.0, "{}", p.model);
        }
    }

    #[test]
    fn a_vehicle_file_parses_with_its_envelope() {
        let p = CruisePoint::of("c310").unwrap();
        let (lo, hi) = p.envelope_m_s();
        let v: toml::Value = toml::from_str(&p.vehicle_toml(lo)).unwrap();
        assert_eq!(v["aircraft"]["jsbsim"].as_str(), Some("c310"));
        assert_eq!(v["flight"]["speed_m_s"].as_float(), Some(lo));
        assert_eq!(v["flight"]["envelope_m_s"][1].as_float(), Some(hi));
    }
}
