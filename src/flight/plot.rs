//! Plot specifications of flights (data to [`crate::report`] plot specs;
//! the drawing is the report module's).

use crate::report::{LineStyle, Panel, RefLine, Series, StackedTimePlot};

use super::{DisturbanceReading, Trace};

/// The y labels of the pitch-angle and pitch-rate panels of a single flight
/// (the aircraft's own signals and the loop's outputs).
const THETA_LABEL: &str = "theta - theta_trim (deg)";
const Q_LABEL: &str = "q (deg/s)";
/// The y labels of the overlay plots: the outputs the loop regulates and
/// Table 2 measures, the aircraft's signal plus the paper's disturbances
/// (`eta` on the rate, integrated into the angle, and `rho` on the angle).
const THETA_OUT_LABEL: &str = "theta + int eta + rho (deg)";
const Q_OUT_LABEL: &str = "q + eta (deg/s)";
/// The same under the input reading, where the outputs are the aircraft's.
const THETA_OUT_INPUT_LABEL: &str = "theta - theta_trim (deg)";
const Q_OUT_INPUT_LABEL: &str = "q (deg/s)";

/// A signal in rad or rad/s as degrees.
fn deg(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x.to_degrees()).collect()
}

/// A series of `trace` against its time base.
fn series(name: &str, trace: &Trace, y: Vec<f64>) -> Series {
    Series::new(name, trace.t_s.clone(), y)
}

/// A panel with its y label.
fn panel(y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        y_label: y_label.into(),
        series,
        ..Panel::default()
    }
}

/// The three stacked panels against time.
fn stacked(title: &str, panels: Vec<Panel>, vlines: Vec<RefLine>) -> StackedTimePlot {
    StackedTimePlot {
        title: title.to_string(),
        x_label: "t (s)".into(),
        panels,
        vlines,
        ..StackedTimePlot::default()
    }
}

/// The stacked plot of one flight: pitch angle with its reference, pitch
/// rate, and the elevon command with the deflection after the command path.
pub fn trace_plot(trace: &Trace, title: &str) -> StackedTimePlot {
    let vlines = trace
        .failure
        .iter()
        .map(|f| RefLine::new(f.t_s, format!("failed: {}", f.reason)))
        .collect();
    // Under the input reading the regulated output is the aircraft's own
    // pitch angle (the disturbances act at the plant input).
    let mut theta =
        vec![series("reference", trace, deg(&trace.reference_rad)).with_style(LineStyle::Dashed)];
    match trace.disturbance {
        DisturbanceReading::Sensor => {
            theta.push(series("theta (aircraft)", trace, deg(&trace.theta_rad)));
            theta.push(series(
                "theta + int eta + rho (regulated)",
                trace,
                deg(&trace.theta_out_rad),
            ));
        }
        DisturbanceReading::Input => theta.push(series(
            "theta (aircraft, regulated; eta, rho at the plant input)",
            trace,
            deg(&trace.theta_rad),
        )),
    }
    theta.push(
        series("theta measured", trace, deg(&trace.theta_meas_rad)).with_style(LineStyle::Dotted),
    );
    let panels = vec![
        panel(THETA_LABEL, theta),
        panel(
            Q_LABEL,
            vec![
                series("q", trace, deg(&trace.q_rad_s)),
                series("q measured", trace, deg(&trace.q_meas_rad_s)).with_style(LineStyle::Dotted),
            ],
        ),
        panel(
            "elevon - trim (norm.)",
            // The deflection where the plant measures one (an existing
            // aircraft without a surface position property has none: no
            // empty legend entry then).
            std::iter::once(series("command", trace, trace.elevon_cmd_norm.clone()))
                .chain(
                    trace
                        .elevon_deflection_norm
                        .iter()
                        .any(|v| v.is_finite())
                        .then(|| {
                            series("deflection", trace, trace.elevon_deflection_norm.clone())
                                .with_style(LineStyle::Dashed)
                        }),
                )
                .collect(),
        ),
    ];
    stacked(title, panels, vlines)
}

/// Overlay of several flights of one scheme (e.g. linear, JSBSim identified,
/// JSBSim physical): the regulated pitch-angle and pitch-rate outputs (the
/// aircraft's signals plus the paper's disturbances, what Table 2 measures)
/// and the elevon command; the first trace's reference is drawn dashed. `traces` pairs a legend label with a
/// trace.
pub fn overlay_plot(title: &str, traces: &[(&str, &Trace)]) -> StackedTimePlot {
    let mut theta = Vec::new();
    let mut q = Vec::new();
    let mut u = Vec::new();
    if let Some((_, first)) = traces.first() {
        theta.push(
            series("reference", first, deg(&first.reference_rad))
                .with_style(LineStyle::Dashed)
                .with_color(7),
        );
    }
    for (i, (label, tr)) in traces.iter().enumerate() {
        let style = if i == 0 {
            LineStyle::Dashed
        } else {
            LineStyle::Solid
        };
        let mk = |y: Vec<f64>| series(label, tr, y).with_style(style).with_color(i);
        theta.push(mk(deg(&tr.theta_out_rad)));
        q.push(mk(deg(&tr.q_out_rad_s)));
        u.push(mk(tr.elevon_cmd_norm.clone()));
    }
    let (theta_label, q_label) = match traces.first().map(|(_, t)| t.disturbance) {
        Some(DisturbanceReading::Input) => (THETA_OUT_INPUT_LABEL, Q_OUT_INPUT_LABEL),
        _ => (THETA_OUT_LABEL, Q_OUT_LABEL),
    };
    let panels = vec![
        panel(theta_label, theta),
        panel(q_label, q),
        panel("elevon command - trim (norm.)", u),
    ];
    stacked(title, panels, Vec::new())
}
