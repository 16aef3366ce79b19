//! Writes an [`Airframe`] as a JSBSim aircraft in the standard layout:
//! `<name>/<name>.xml`, `<name>/Engines/{imcwing_motor,imcwing_prop}.xml`,
//! `<name>/reset00.xml` (JSBSim searches `aircraft/<model>/Engines` before
//! its engine path).
//!
//! Lift, drag and pitching moment are tables over alpha (-180..180 deg) that
//! are exactly linear between the stall angles, so the linearisation sees
//! the matched slopes; past stall they blend smoothly (a Gaussian blend that
//! starts with zero slope at the stall angle) into flat-plate values
//! `CL = 1.8 sin a cos a`, `CD = CD0 + 1.3 sin^2 a` with a nose-down
//! `Cm = Cm0 - 0.55 sin a`, so the pi/6 step of the paper meets a benign,
//! recoverable stall.

use std::fmt::Write as _;
use std::path::Path;

use super::matching::Airframe;
use super::AircraftError;
use crate::report::write_atomic;

/// File stem of the engine (motor) file.
pub const MOTOR_FILE: &str = "imcwing_motor";
/// File stem of the propeller file.
pub const PROP_FILE: &str = "imcwing_prop";
/// Initial-condition file name (without `.xml`).
pub const RESET_FILE: &str = "reset00";

/// One row of the alpha tables: (alpha rad, CL, CD, Cm) without elevon.
fn alpha_rows(a: &Airframe) -> Vec<(f64, f64, f64, f64)> {
    let c = &a.aero;
    let w = 3f64.to_radians();
    let mut degs: Vec<i32> = vec![-180, -150, -120, -90, -60, -45, -35];
    degs.extend(-30..=30);
    degs.extend([35, 45, 60, 90, 120, 150, 180]);
    degs.iter()
        .map(|&d| {
            let al = f64::from(d).to_radians();
            let s = if al > c.alpha_stall_rad {
                1.0 - (-((al - c.alpha_stall_rad) / w).powi(2)).exp()
            } else if al < c.alpha_stall_neg_rad {
                1.0 - (-((al - c.alpha_stall_neg_rad) / w).powi(2)).exp()
            } else {
                0.0
            };
            let cl_lin = c.cl0 + c.cl_alpha * al;
            let cl = (1.0 - s) * cl_lin + s * 1.8 * al.sin() * al.cos();
            let cd = (1.0 - s) * (c.cd0 + c.k_induced * cl_lin * cl_lin)
                + s * (c.cd0 + 1.3 * al.sin().powi(2));
            let cm = (1.0 - s) * (c.cm0 + c.cm_alpha * al) + s * (c.cm0 - 0.55 * al.sin());
            (al, cl, cd, cm)
        })
        .collect()
}

fn table(rows: &[(f64, f64, f64, f64)], pick: fn(&(f64, f64, f64, f64)) -> f64) -> String {
    let mut s = String::new();
    for r in rows {
        let _ = writeln!(s, "            {:>12.8} {:>12.8}", r.0, pick(r));
    }
    s
}

/// `qbar S [ref length] [factors...] value` as a JSBSim product.
fn product(reference: &str, props: &[&str], value: f64) -> String {
    let mut s = String::from(
        "<product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property>",
    );
    if !reference.is_empty() {
        let _ = write!(s, "<property>{reference}</property>");
    }
    for p in props {
        let _ = write!(s, "<property>{p}</property>");
    }
    let _ = write!(s, "<value>{value:.8}</value></product>");
    s
}

fn function(name: &str, doc: &str, body: &str) -> String {
    format!("      <function name=\"{name}\">\n        <description>{doc}</description>\n        {body}\n      </function>\n")
}

fn engine(y: f64, sense: f64, x: f64) -> String {
    format!(
        "    <engine file=\"{MOTOR_FILE}\">\n      <thruster file=\"{PROP_FILE}\">\n        <location unit=\"M\"><x>{x:.4}</x><y>{y:.4}</y><z>0</z></location>\n        <orient unit=\"DEG\"><roll>0</roll><pitch>0</pitch><yaw>0</yaw></orient>\n        <sense>{sense:.0}</sense>\n        <p_factor>0</p_factor>\n      </thruster>\n    </engine>\n"
    )
}

/// What the paper's aircraft files say they are matched to.
pub const PAPER_MODEL_LABEL: &str = "identified pitch-rate model Q_d of Zolotas 2023 eq. (1)";

/// The aircraft file text of one of the paper's aircraft.
pub fn aircraft_xml(name: &str, a: &Airframe) -> String {
    aircraft_xml_for(name, a, PAPER_MODEL_LABEL)
}

/// The aircraft file text, its description naming `model_label` (what the
/// aerodynamics were matched to; XML text, no markup).
pub fn aircraft_xml_for(name: &str, a: &Airframe, model_label: &str) -> String {
    let c = &a.aero;
    let p = &a.planform;
    let rows = alpha_rows(a);
    let lon = "metrics/cbarw-ft";
    let lat = "metrics/bw-ft";
    let sym = "fcs/elevon-sym-rad";
    let asym = "fcs/elevon-asym-rad";
    let alpha_table = |pick: fn(&(f64, f64, f64, f64)) -> f64, reference: &str| {
        let r = if reference.is_empty() {
            String::new()
        } else {
            format!("<property>{reference}</property>")
        };
        format!(
            "<product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property>{r}\n          <table>\n            <independentVar lookup=\"row\">aero/alpha-rad</independentVar>\n            <tableData>\n{}            </tableData>\n          </table>\n        </product>",
            table(&rows, pick)
        )
    };
    let mut aero = String::new();
    aero.push_str("    <axis name=\"LIFT\">\n");
    aero.push_str(&function(
        "aero/force/lift_alpha",
        "CL(alpha): linear between the stall angles, flat plate beyond",
        &alpha_table(|r| r.1, ""),
    ));
    aero.push_str(&function(
        "aero/force/lift_elevon",
        "CL_de * symmetric elevon",
        &product("", &[sym], c.cl_de),
    ));
    aero.push_str("    </axis>\n    <axis name=\"DRAG\">\n");
    aero.push_str(&function(
        "aero/force/drag_alpha",
        "CD0 + k CL^2, flat plate beyond stall",
        &alpha_table(|r| r.2, ""),
    ));
    aero.push_str(&function(
        "aero/force/drag_elevon",
        "CD_de2 * de^2",
        &product("", &[sym, sym], c.cd_de2),
    ));
    aero.push_str(&function(
        "aero/force/drag_beta",
        "CD_beta2 * beta^2",
        &product("", &["aero/beta-rad", "aero/beta-rad"], 0.2),
    ));
    aero.push_str("    </axis>\n    <axis name=\"SIDE\">\n");
    aero.push_str(&function(
        "aero/force/side_beta",
        "CY_beta * beta",
        &product("", &["aero/beta-rad"], c.cy_beta),
    ));
    aero.push_str("    </axis>\n    <axis name=\"ROLL\">\n");
    aero.push_str(&function(
        "aero/moment/roll_beta",
        "Cl_beta * beta",
        &product(lat, &["aero/beta-rad"], c.cl_beta),
    ));
    aero.push_str(&function(
        "aero/moment/roll_p",
        "Cl_p * p b/2V",
        &product(lat, &["aero/bi2vel", "velocities/p-aero-rad_sec"], c.cl_p),
    ));
    aero.push_str(&function(
        "aero/moment/roll_r",
        "Cl_r * r b/2V",
        &product(lat, &["aero/bi2vel", "velocities/r-aero-rad_sec"], c.cl_r),
    ));
    aero.push_str(&function(
        "aero/moment/roll_elevon",
        "Cl_da * antisymmetric elevon",
        &product(lat, &[asym], c.cl_da),
    ));
    aero.push_str("    </axis>\n    <axis name=\"PITCH\">\n");
    aero.push_str(&function(
        "aero/moment/pitch_alpha",
        "Cm0 + Cm_alpha alpha about the CG, nose-down break past stall",
        &alpha_table(|r| r.3, lon),
    ));
    aero.push_str(&function(
        "aero/moment/pitch_q",
        "Cm_q * q c/2V",
        &product(lon, &["aero/ci2vel", "velocities/q-aero-rad_sec"], c.cm_q),
    ));
    aero.push_str(&function(
        "aero/moment/pitch_elevon",
        "Cm_de * symmetric elevon",
        &product(lon, &[sym], c.cm_de),
    ));
    aero.push_str("    </axis>\n    <axis name=\"YAW\">\n");
    aero.push_str(&function(
        "aero/moment/yaw_beta",
        "Cn_beta * beta",
        &product(lat, &["aero/beta-rad"], c.cn_beta),
    ));
    aero.push_str(&function(
        "aero/moment/yaw_p",
        "Cn_p * p b/2V",
        &product(lat, &["aero/bi2vel", "velocities/p-aero-rad_sec"], c.cn_p),
    ));
    aero.push_str(&function(
        "aero/moment/yaw_r",
        "Cn_r * r b/2V",
        &product(lat, &["aero/bi2vel", "velocities/r-aero-rad_sec"], c.cn_r),
    ));
    aero.push_str(&function(
        "aero/moment/yaw_elevon",
        "Cn_da * antisymmetric elevon",
        &product(lat, &[asym], c.cn_da),
    ));
    aero.push_str("    </axis>\n");

    let x_prop = p.root_chord_m + 0.02;
    format!(
        r#"<?xml version="1.0"?>
<!-- Generated by `imcpitch match-aircraft` (src/aircraft/xml.rs); edit the
     derivation, not this file. Hypothesis: {hyp}. -->
<fdm_config name="{name}" version="2.0" release="BETA">
  <fileheader>
    <author>imcpitch match-aircraft</author>
    <filecreationdate>generated</filecreationdate>
    <description>Tailless {sweep}-deg swept flying wing (span {b_short} m, length {len} m, {mass_short} kg, two
      counter-rotating electric pusher motors, two elevons), aerodynamics matched to the
      {model_label} under the "{hyp}" hypothesis.
      Pitch command: fcs/elevator-cmd-norm + fcs/pitch-trim-cmd-norm (-1..1); positive
      command deflects the elevons trailing edge {te_dir}.</description>
    <license licenseName="MIT OR Apache-2.0"/>
    <reference refID="Zolotas2023" author="A. Zolotas" title="Simple Internal Model-Based Robust Control Design for a Non-Minimum Phase Unmanned Aerial Vehicle, Machines 11(4) 498" date="2023"/>
    <reference refID="Saengphet2017" author="W. Saengphet et al." title="Implementation of system identification and flight control system for UAV, ICCAR 2017" date="2017"/>
  </fileheader>
  <metrics>
    <wingarea unit="M2">{s:.6}</wingarea>
    <wingspan unit="M">{b:.6}</wingspan>
    <chord unit="M">{mac:.6}</chord>
    <htailarea unit="M2">0</htailarea>
    <htailarm unit="M">0</htailarm>
    <vtailarea unit="M2">0</vtailarea>
    <vtailarm unit="M">0</vtailarm>
    <!-- Moments are given about the CG: the aerodynamic reference point is the CG. -->
    <location name="AERORP" unit="M"><x>{xcg:.6}</x><y>0</y><z>0</z></location>
    <location name="EYEPOINT" unit="M"><x>0.05</x><y>0</y><z>0.02</z></location>
    <location name="VRP" unit="M"><x>0</x><y>0</y><z>0</z></location>
  </metrics>
  <mass_balance>
    <ixx unit="KG*M2">{ixx:.8}</ixx>
    <iyy unit="KG*M2">{iyy:.8}</iyy>
    <izz unit="KG*M2">{izz:.8}</izz>
    <ixz unit="KG*M2">0</ixz>
    <emptywt unit="KG">{mass:.6}</emptywt>
    <location name="CG" unit="M"><x>{xcg:.6}</x><y>0</y><z>0</z></location>
  </mass_balance>
  <!-- No contact points: the harness flies airborne only and ends a flight at its
       ground-clearance limit; JSBSim evaluates every contact's height above the
       ground at every step (about a sixth of a step's cost with three). -->
  <ground_reactions>
  </ground_reactions>
  <propulsion>
    <!-- Two counter-rotating motors: torque and gyroscopic moments cancel. -->
{e_left}{e_right}  </propulsion>
  <flight_control name="{name}-fcs">
    <channel name="Pitch">
      <summer name="fcs/pitch-sum-norm">
        <input>fcs/elevator-cmd-norm</input>
        <input>fcs/pitch-trim-cmd-norm</input>
        <clipto><min>-1</min><max>1</max></clipto>
      </summer>
      <pure_gain name="fcs/elevon-pitch-norm">
        <input>fcs/pitch-sum-norm</input>
        <gain>{sign:.1}</gain>
      </pure_gain>
    </channel>
    <channel name="Roll">
      <summer name="fcs/roll-sum-norm">
        <input>fcs/aileron-cmd-norm</input>
        <input>fcs/roll-trim-cmd-norm</input>
        <clipto><min>-1</min><max>1</max></clipto>
      </summer>
    </channel>
    <channel name="Elevon mixer">
      <summer name="fcs/left-elevon-norm">
        <input>fcs/elevon-pitch-norm</input>
        <input>fcs/roll-sum-norm</input>
        <clipto><min>-1</min><max>1</max></clipto>
      </summer>
      <summer name="fcs/right-elevon-norm">
        <input>fcs/elevon-pitch-norm</input>
        <input>-fcs/roll-sum-norm</input>
        <clipto><min>-1</min><max>1</max></clipto>
      </summer>
      <pure_gain name="fcs/left-elevon-pos-rad">
        <input>fcs/left-elevon-norm</input>
        <gain>{dmax:.8}</gain>
      </pure_gain>
      <pure_gain name="fcs/right-elevon-pos-rad">
        <input>fcs/right-elevon-norm</input>
        <gain>{dmax:.8}</gain>
      </pure_gain>
      <fcs_function name="fcs/elevon-sym-rad">
        <function><product><value>0.5</value><sum><property>fcs/left-elevon-pos-rad</property><property>fcs/right-elevon-pos-rad</property></sum></product></function>
      </fcs_function>
      <fcs_function name="fcs/elevon-asym-rad">
        <function><product><value>0.5</value><difference><property>fcs/left-elevon-pos-rad</property><property>fcs/right-elevon-pos-rad</property></difference></product></function>
      </fcs_function>
    </channel>
  </flight_control>
  <aerodynamics>
{aero}  </aerodynamics>
</fdm_config>
"#,
        hyp = a.hypothesis.id(),
        sweep = crate::report::fmt_short(p.sweep_le_rad.to_degrees(), 4),
        b_short = crate::report::fmt_short(p.span_m, 4),
        len = crate::report::fmt_short(p.length_m(), 4),
        mass_short = crate::report::fmt_short(a.choices.mass_kg, 4),
        te_dir = if a.pitch_sign > 0.0 { "down" } else { "up" },
        s = p.area_m2(),
        b = p.span_m,
        mac = p.mac_m(),
        xcg = a.x_cg_m,
        ixx = a.ixx_kg_m2,
        iyy = a.iyy_kg_m2,
        izz = a.izz_kg_m2,
        mass = a.choices.mass_kg,
        e_left = engine(-0.12, 1.0, x_prop),
        e_right = engine(0.12, -1.0, x_prop),
        sign = a.pitch_sign,
        dmax = a.choices.elevon_max_rad,
    )
}

/// The motor file: a brushless motor as JSBSim's electric engine.
pub fn motor_xml(a: &Airframe) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<!-- Generated by `imcpitch match-aircraft`. One brushless motor. -->\n<electric_engine name=\"{MOTOR_FILE}\">\n  <power unit=\"WATTS\">{:.1}</power>\n</electric_engine>\n",
        a.motor_power_w
    )
}

/// The propeller file: a fixed-pitch 7 in two-blade propeller with
/// parametric coefficients `CT = 0.11 (1 - (J/0.85)^2)`,
/// `CP = 0.055 + 0.01 J - 0.04 J^2` (peak efficiency about 0.7 near J = 0.6).
///
/// The rotor inertia (1.5e-4 kg m^2, motor bell and propeller, about five
/// times a bare 7 in propeller) keeps the rotor time constant above JSBSim's
/// fixed 0.5 s steady-state step (FGPropulsion::GetSteadyState, used by its
/// trim and linearisation), which a bare propeller makes diverge; it only
/// slows the speed loop, far below the pitch band.
pub fn prop_xml(a: &Airframe) -> String {
    let scale = a.choices.prop_scale;
    // The paper's propeller is written exactly as it always was.
    let (ixx, diameter) = if scale == 1.0 {
        ("1.5e-04".to_owned(), "7".to_owned())
    } else {
        (
            format!("{:.4e}", 1.5e-4 * scale.powi(5)),
            format!("{:.4}", 7.0 * scale),
        )
    };
    let mut ct = String::new();
    let mut cp = String::new();
    for i in 0..=14 {
        let j = f64::from(i) * 0.1;
        let _ = writeln!(
            ct,
            "      {j:.2} {:>9.5}",
            0.11 * (1.0 - (j / 0.85).powi(2))
        );
        let _ = writeln!(cp, "      {j:.2} {:>9.5}", 0.055 + 0.01 * j - 0.04 * j * j);
    }
    format!(
        "<?xml version=\"1.0\"?>\n<!-- Generated by `imcpitch match-aircraft`. -->\n<propeller name=\"{PROP_FILE}\" version=\"1.1\">\n  <ixx unit=\"KG*M2\">{ixx}</ixx>\n  <diameter unit=\"IN\">{diameter}</diameter>\n  <numblades>2</numblades>\n  <constspeed>0</constspeed>\n  <table name=\"C_THRUST\" type=\"internal\">\n    <tableData>\n{ct}    </tableData>\n  </table>\n  <table name=\"C_POWER\" type=\"internal\">\n    <tableData>\n{cp}    </tableData>\n  </table>\n</propeller>\n"
    )
}

/// The initial-condition file: level flight at the trim speed and altitude
/// with the derivation's alpha (engines not flagged running: a JSBSim
/// 'running' flag sets the throttle to 1 in RunIC).
pub fn reset_xml(a: &Airframe) -> String {
    let ft = 0.3048;
    format!(
        "<?xml version=\"1.0\"?>\n<!-- Generated by `imcpitch match-aircraft`. Level flight at the nominal trim speed. -->\n<initialize name=\"{RESET_FILE}\">\n  <vt unit=\"FT/SEC\">{:.6}</vt>\n  <altitudeMSL unit=\"FT\">{:.6}</altitudeMSL>\n  <elevation unit=\"FT\">0</elevation>\n  <alpha unit=\"DEG\">{:.6}</alpha>\n  <gamma unit=\"DEG\">0</gamma>\n  <psi unit=\"DEG\">0</psi>\n</initialize>\n",
        a.choices.trim_speed_m_s / ft,
        a.choices.altitude_m / ft,
        a.alpha_trim_rad.to_degrees()
    )
}

/// Writes all files of one airframe under `aircraft_dir/<name>/` (atomic).
///
/// # Errors
/// [`AircraftError::Write`] naming the file.
pub fn write_airframe(aircraft_dir: &Path, name: &str, a: &Airframe) -> Result<(), AircraftError> {
    write_airframe_for(aircraft_dir, name, a, PAPER_MODEL_LABEL)
}

/// [`write_airframe`] with the description naming `model_label` (see
/// [`aircraft_xml_for`]).
///
/// # Errors
/// [`AircraftError::Write`] naming the file.
pub fn write_airframe_for(
    aircraft_dir: &Path,
    name: &str,
    a: &Airframe,
    model_label: &str,
) -> Result<(), AircraftError> {
    let dir = aircraft_dir.join(name);
    let files = [
        (
            dir.join(format!("{name}.xml")),
            aircraft_xml_for(name, a, model_label),
        ),
        (
            dir.join("Engines").join(format!("{MOTOR_FILE}.xml")),
            motor_xml(a),
        ),
        (
            dir.join("Engines").join(format!("{PROP_FILE}.xml")),
            prop_xml(a),
        ),
        (dir.join(format!("{RESET_FILE}.xml")), reset_xml(a)),
    ];
    for (path, text) in files {
        write_atomic(&path, text.as_bytes()).map_err(|e| AircraftError::Write {
            path: path.clone(),
            message: e.to_string(),
        })?;
    }
    Ok(())
}
