//! JSBSim property names used by the project, with their JSBSim unit suffixes.
//!
//! Reading or writing any of these through [`Fdm`](super::Fdm) converts the
//! value to or from SI according to the suffix (see [`unit_of`](super::unit_of)):
//! `THETA_RAD` is in rad, `U_FPS` is handed out in m/s, `H_SL_FT` in m.

// Simulation.
/// Simulation time (s).
pub const SIM_TIME_SEC: &str = "simulation/sim-time-sec";
/// Integration step (s).
pub const DT_SEC: &str = "simulation/dt";

// Atmosphere.
/// The folder of the atmosphere's overrides (`temperature`, `pressure`,
/// `density` below it replace the model's values): created empty at load
/// ([`Fdm::load_model`](super::Fdm::load_model)).
pub const ATMOSPHERE_OVERRIDE: &str = "atmosphere/override";
/// Static temperature at the aircraft (K).
pub const TEMPERATURE_R: &str = "atmosphere/T-R";
/// Static pressure at the aircraft (Pa).
pub const PRESSURE_PSF: &str = "atmosphere/P-psf";

// Attitude.
/// Pitch angle θ (rad).
pub const THETA_RAD: &str = "attitude/theta-rad";
/// Roll angle φ (rad).
pub const PHI_RAD: &str = "attitude/phi-rad";
/// Heading ψ (rad).
pub const PSI_RAD: &str = "attitude/psi-rad";

// Aerodynamic angles.
/// Angle of attack α (rad).
pub const ALPHA_RAD: &str = "aero/alpha-rad";
/// Sideslip β (rad).
pub const BETA_RAD: &str = "aero/beta-rad";
/// Flight-path angle γ (rad).
pub const GAMMA_RAD: &str = "flight-path/gamma-rad";
/// Dynamic pressure q̄ (psf in JSBSim; Pa here).
pub const QBAR_PSF: &str = "aero/qbar-psf";

// Body rates.
/// Roll rate p (rad/s).
pub const P_RAD_SEC: &str = "velocities/p-rad_sec";
/// Pitch rate q (rad/s).
pub const Q_RAD_SEC: &str = "velocities/q-rad_sec";
/// Yaw rate r (rad/s).
pub const R_RAD_SEC: &str = "velocities/r-rad_sec";

// Velocities.
/// Body-axis velocity u (ft/s in JSBSim; m/s here).
pub const U_FPS: &str = "velocities/u-fps";
/// Body-axis velocity v (ft/s in JSBSim; m/s here).
pub const V_FPS: &str = "velocities/v-fps";
/// Body-axis velocity w (ft/s in JSBSim; m/s here).
pub const W_FPS: &str = "velocities/w-fps";
/// True airspeed (ft/s in JSBSim; m/s here).
pub const VT_FPS: &str = "velocities/vt-fps";
/// Calibrated airspeed (kt in JSBSim; m/s here).
pub const VC_KTS: &str = "velocities/vc-kts";
/// Climb rate (ft/s in JSBSim; m/s here).
pub const H_DOT_FPS: &str = "velocities/h-dot-fps";
/// Mach number.
pub const MACH: &str = "velocities/mach";

// Position.
/// Altitude above sea level (ft in JSBSim; m here).
pub const H_SL_FT: &str = "position/h-sl-ft";
/// Altitude above ground level (ft in JSBSim; m here).
pub const H_AGL_FT: &str = "position/h-agl-ft";

// Accelerations (body axes).
/// u̇ (ft/s² in JSBSim; m/s² here).
pub const UDOT_FT_SEC2: &str = "accelerations/udot-ft_sec2";
/// ẇ (ft/s² in JSBSim; m/s² here).
pub const WDOT_FT_SEC2: &str = "accelerations/wdot-ft_sec2";
/// q̇ (rad/s²).
pub const QDOT_RAD_SEC2: &str = "accelerations/qdot-rad_sec2";

// Flight controls.
/// Elevator command, normalised (-1..1).
pub const ELEVATOR_CMD_NORM: &str = "fcs/elevator-cmd-norm";
/// Pitch trim command, normalised.
pub const PITCH_TRIM_CMD_NORM: &str = "fcs/pitch-trim-cmd-norm";
/// Landing gear command (1 down, 0 up).
pub const GEAR_CMD_NORM: &str = "gear/gear-cmd-norm";
/// Landing gear position (1 down, 0 up).
pub const GEAR_POS_NORM: &str = "gear/gear-pos-norm";
/// Holds the aircraft in place (accelerations zero) while the FCS runs
/// (0 or 1): JSBSim's `forces/hold-down`.
pub const HOLD_DOWN: &str = "forces/hold-down";
/// Aileron command, normalised.
pub const AILERON_CMD_NORM: &str = "fcs/aileron-cmd-norm";
/// Rudder command, normalised.
pub const RUDDER_CMD_NORM: &str = "fcs/rudder-cmd-norm";
/// Throttle command of engine 0, normalised (0..1).
pub const THROTTLE_CMD_NORM: &str = "fcs/throttle-cmd-norm";
/// Elevator position (rad).
pub const ELEVATOR_POS_RAD: &str = "fcs/elevator-pos-rad";
/// Elevator position, normalised.
pub const ELEVATOR_POS_NORM: &str = "fcs/elevator-pos-norm";

// Mass properties.
/// Total mass (slugs in JSBSim; kg here).
pub const MASS_SLUGS: &str = "inertia/mass-slugs";
/// Pitch moment of inertia (slug ft² in JSBSim; kg m² here).
pub const IYY_SLUGS_FT2: &str = "inertia/iyy-slugs_ft2";

// Initial conditions (set before `run_ic`).
/// IC: true airspeed (ft/s in JSBSim; m/s here).
pub const IC_VT_FPS: &str = "ic/vt-fps";
/// IC: body velocity u (ft/s in JSBSim; m/s here).
pub const IC_U_FPS: &str = "ic/u-fps";
/// IC: body velocity w (ft/s in JSBSim; m/s here).
pub const IC_W_FPS: &str = "ic/w-fps";
/// IC: altitude above sea level (ft in JSBSim; m here).
pub const IC_H_SL_FT: &str = "ic/h-sl-ft";
/// IC: angle of attack (rad).
pub const IC_ALPHA_RAD: &str = "ic/alpha-rad";
/// IC: pitch angle (rad).
pub const IC_THETA_RAD: &str = "ic/theta-rad";
/// IC: flight-path angle (rad).
pub const IC_GAMMA_RAD: &str = "ic/gamma-rad";
/// IC: pitch rate (rad/s).
pub const IC_Q_RAD_SEC: &str = "ic/q-rad_sec";
/// IC: bank angle (rad).
pub const IC_PHI_RAD: &str = "ic/phi-rad";
/// IC: heading (rad).
pub const IC_PSI_TRUE_RAD: &str = "ic/psi-true-rad";
/// IC: geocentric latitude (rad).
pub const IC_LAT_GC_RAD: &str = "ic/lat-gc-rad";
/// IC: longitude (rad).
pub const IC_LONG_GC_RAD: &str = "ic/long-gc-rad";

// Propulsion.
/// Starts all engines when set to 1 (-1 for all engines in JSBSim).
pub const SET_RUNNING: &str = "propulsion/set-running";

/// Every constant above (checked against a loaded model in `tests/fdm.rs`).
pub const ALL: &[&str] = &[
    SIM_TIME_SEC,
    GEAR_CMD_NORM,
    GEAR_POS_NORM,
    DT_SEC,
    THETA_RAD,
    PHI_RAD,
    PSI_RAD,
    ALPHA_RAD,
    BETA_RAD,
    GAMMA_RAD,
    QBAR_PSF,
    P_RAD_SEC,
    Q_RAD_SEC,
    R_RAD_SEC,
    U_FPS,
    V_FPS,
    W_FPS,
    VT_FPS,
    VC_KTS,
    H_DOT_FPS,
    MACH,
    H_SL_FT,
    H_AGL_FT,
    UDOT_FT_SEC2,
    WDOT_FT_SEC2,
    QDOT_RAD_SEC2,
    ELEVATOR_CMD_NORM,
    PITCH_TRIM_CMD_NORM,
    AILERON_CMD_NORM,
    RUDDER_CMD_NORM,
    THROTTLE_CMD_NORM,
    ELEVATOR_POS_RAD,
    ELEVATOR_POS_NORM,
    MASS_SLUGS,
    IYY_SLUGS_FT2,
    IC_VT_FPS,
    IC_U_FPS,
    IC_W_FPS,
    IC_H_SL_FT,
    IC_ALPHA_RAD,
    IC_THETA_RAD,
    IC_GAMMA_RAD,
    IC_Q_RAD_SEC,
    IC_PHI_RAD,
    IC_PSI_TRUE_RAD,
    IC_LAT_GC_RAD,
    IC_LONG_GC_RAD,
    SET_RUNNING,
    ATMOSPHERE_OVERRIDE,
    TEMPERATURE_R,
    PRESSURE_PSF,
];
