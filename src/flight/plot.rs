//! Plot specifications of flights (data to [`crate::report`] plot specs;
//! the drawing is the report module's).

use crate::report::{LineStyle, Panel, RefLine, Series, StackedTimePlot};

use super::Trace;

/// The stacked plot of one flight: pitch angle with its reference, pitch
/// rate, and the elevon command with the deflection after the command path.
pub fn trace_plot(trace: &Trace, title: &str) -> StackedTimePlot {
    let t = &trace.t_s;
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<_>>();
    let mut vlines = Vec::new();
    if let Some(f) = &trace.failure {
        vlines.push(RefLine::new(f.t_s, format!("failed: {}", f.reason)));
    }
    StackedTimePlot {
        title: title.to_string(),
        x_label: "t (s)".into(),
        panels: vec![
            Panel {
                y_label: "theta - theta_trim (deg)".into(),
                series: vec![
                    Series::new("reference", t.clone(), deg(&trace.reference_rad))
                        .with_style(LineStyle::Dashed),
                    Series::new("theta", t.clone(), deg(&trace.theta_rad)),
                    Series::new("theta measured", t.clone(), deg(&trace.theta_meas_rad))
                        .with_style(LineStyle::Dotted),
                ],
                ..Panel::default()
            },
            Panel {
                y_label: "q (deg/s)".into(),
                series: vec![
                    Series::new("q", t.clone(), deg(&trace.q_rad_s)),
                    Series::new("q measured", t.clone(), deg(&trace.q_meas_rad_s))
                        .with_style(LineStyle::Dotted),
                ],
                ..Panel::default()
            },
            Panel {
                y_label: "elevon - trim (norm.)".into(),
                series: vec![
                    Series::new("command", t.clone(), trace.elevon_cmd_norm.clone()),
                    Series::new(
                        "deflection",
                        t.clone(),
                        trace.elevon_deflection_norm.clone(),
                    )
                    .with_style(LineStyle::Dashed),
                ],
                ..Panel::default()
            },
        ],
        vlines,
        ..StackedTimePlot::default()
    }
}

/// Overlay of several flights of one scheme (e.g. linear, JSBSim identified,
/// JSBSim physical): pitch angle, pitch rate and elevon command; the first
/// trace's reference is drawn dashed. `traces` pairs a legend label with a
/// trace.
pub fn overlay_plot(title: &str, traces: &[(&str, &Trace)]) -> StackedTimePlot {
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<_>>();
    let mut theta = Vec::new();
    let mut q = Vec::new();
    let mut u = Vec::new();
    if let Some((_, first)) = traces.first() {
        theta.push(
            Series::new("reference", first.t_s.clone(), deg(&first.reference_rad))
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
        let mk = |y: Vec<f64>| {
            Series::new(*label, tr.t_s.clone(), y)
                .with_style(style)
                .with_color(i)
        };
        theta.push(mk(deg(&tr.theta_rad)));
        q.push(mk(deg(&tr.q_rad_s)));
        u.push(mk(tr.elevon_cmd_norm.clone()));
    }
    StackedTimePlot {
        title: title.to_string(),
        x_label: "t (s)".into(),
        panels: vec![
            Panel {
                y_label: "theta - theta_trim (deg)".into(),
                series: theta,
                ..Panel::default()
            },
            Panel {
                y_label: "q (deg/s)".into(),
                series: q,
                ..Panel::default()
            },
            Panel {
                y_label: "elevon command - trim (norm.)".into(),
                series: u,
                ..Panel::default()
            },
        ],
        ..StackedTimePlot::default()
    }
}
