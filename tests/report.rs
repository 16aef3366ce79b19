//! Integration tests of the report writers and plots.
//!
//! Set `IMCPITCH_PLOT_SAMPLES=<dir>` to keep a copy of every SVG drawn here
//! (for looking at them; they are not committed).

use std::f64::consts::{FRAC_PI_3, FRAC_PI_6};
use std::fs;
use std::path::{Path, PathBuf};

use imcpitch::report::*;
use serde::{Deserialize, Serialize};

fn keep_sample(p: &Path) {
    if let Ok(dir) = std::env::var("IMCPITCH_PLOT_SAMPLES") {
        let dir = PathBuf::from(dir);
        fs::create_dir_all(&dir).unwrap();
        fs::copy(p, dir.join(p.file_name().unwrap())).unwrap();
    }
}

/// Files in `dir` whose name marks a temporary file of `write_atomic`.
fn temp_files(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp."))
        .collect()
}

/// Reads an SVG and checks it is well-formed enough: one root element,
/// closed, and every `<text>` closed.
fn read_svg(p: &Path) -> String {
    keep_sample(p);
    let s = fs::read_to_string(p).unwrap();
    assert!(
        s.trim_start().starts_with("<svg"),
        "{}",
        &s[..s.len().min(80)]
    );
    assert!(s.trim_end().ends_with("</svg>"));
    assert_eq!(s.matches("<svg").count(), 1);
    assert_eq!(s.matches("<text").count(), s.matches("</text>").count());
    s
}

fn sine(n: usize, t_end: f64, f: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..n).map(|i| t_end * i as f64 / (n - 1) as f64).collect();
    let y = t.iter().map(|&x| f(x)).collect();
    (t, y)
}

#[derive(Debug, Serialize, Deserialize, PartialEq, Clone)]
struct Run {
    index: u64,
    speed_m_s: f64,
    settling_s: f64,
    failure: String,
}

fn run(i: u64) -> Run {
    Run {
        index: i,
        speed_m_s: 18.0 + i as f64,
        settling_s: 0.5 * i as f64,
        // Odd runs carry a reason with a comma and quotes (CSV quoting).
        failure: if i % 2 == 1 {
            "stall, \"deep\"".into()
        } else {
            String::new()
        },
    }
}

#[test]
fn write_atomic_replaces_and_leaves_no_temp() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("nested/deeper/out.txt");
    write_atomic(&p, b"first").unwrap();
    write_atomic(&p, b"second").unwrap();
    assert_eq!(fs::read(&p).unwrap(), b"second");
    assert!(temp_files(p.parent().unwrap()).is_empty());
}

#[test]
fn write_atomic_error_names_path_and_keeps_old_content() {
    let dir = tempfile::tempdir().unwrap();
    // The "parent directory" is a regular file: creating it must fail.
    let blocker = dir.path().join("blocker");
    fs::write(&blocker, b"x").unwrap();
    let p = blocker.join("out.json");
    let err = write_json_atomic(&p, &vec![1, 2]).unwrap_err();
    assert!(matches!(err, ReportError::Io { .. }), "{err}");
    assert!(err.to_string().contains("blocker"), "{err}");

    // The target is a directory: rename fails, the old "content" (the
    // directory) survives and the temp file is removed.
    let target = dir.path().join("is_a_dir");
    fs::create_dir(&target).unwrap();
    fs::write(target.join("inside"), b"keep").unwrap();
    let err = write_atomic(&target, b"new").unwrap_err();
    assert!(err.to_string().contains("is_a_dir"), "{err}");
    assert_eq!(fs::read(target.join("inside")).unwrap(), b"keep");
    assert!(temp_files(dir.path()).is_empty());
}

#[test]
fn json_and_csv_writers() {
    let dir = tempfile::tempdir().unwrap();
    let rows: Vec<Run> = (0..3).map(run).collect();
    write_json_atomic(dir.path().join("r.json"), &rows).unwrap();
    let back: Vec<Run> =
        serde_json::from_str(&fs::read_to_string(dir.path().join("r.json")).unwrap()).unwrap();
    assert_eq!(back, rows);

    write_csv_atomic(dir.path().join("r.csv"), &rows).unwrap();
    let text = fs::read_to_string(dir.path().join("r.csv")).unwrap();
    assert!(text.starts_with("index,speed_m_s,settling_s,failure\n"));
    let mut rdr = csv::Reader::from_path(dir.path().join("r.csv")).unwrap();
    let back: Vec<Run> = rdr.deserialize().map(Result::unwrap).collect();
    assert_eq!(back, rows);
}

#[test]
fn csv_appender_resume_drops_torn_last_row() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("campaign/runs.csv");
    let mut app = CsvAppender::create(&p).unwrap();
    for i in 0..4 {
        app.append(&run(i)).unwrap();
    }
    app.sync().unwrap();
    drop(app);
    let complete = fs::read(&p).unwrap();

    // Simulate a crash in the middle of row 4 (and, separately, in the middle
    // of a quoted field, where a naive newline split would be fooled).
    let mut torn_row = Vec::new();
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(&mut torn_row);
    w.serialize(run(5)).unwrap();
    drop(w);
    for cut in [1, torn_row.len() / 2, torn_row.len() - 1] {
        let mut bytes = complete.clone();
        bytes.extend_from_slice(&torn_row[..cut]);
        fs::write(&p, &bytes).unwrap();

        let (mut app, rows) = CsvAppender::open_resume::<Run>(&p).unwrap();
        assert_eq!(rows, (0..4).map(run).collect::<Vec<_>>(), "cut {cut}");
        assert_eq!(app.rows(), 4);
        assert_eq!(fs::read(&p).unwrap(), complete, "cut {cut}: not truncated");
        app.append(&run(5)).unwrap();
        drop(app);
        let (_, rows) = CsvAppender::open_resume::<Run>(&p).unwrap();
        let expect: Vec<Run> = (0..4).map(run).chain([run(5)]).collect();
        assert_eq!(rows, expect, "cut {cut}: continued");
    }
}

#[test]
fn csv_appender_resume_of_missing_file_starts_fresh() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("new.csv");
    let (mut app, rows) = CsvAppender::open_resume::<Run>(&p).unwrap();
    assert!(rows.is_empty());
    app.append(&run(0)).unwrap();
    drop(app);
    let text = fs::read_to_string(&p).unwrap();
    assert_eq!(text.lines().count(), 2, "header + one row: {text}");
}

#[test]
fn line_plot_contains_title_legend_labels() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("line.svg");
    let (t, y1) = sine(400, 10.0, |t| (1.0 - (-t).exp()) * FRAC_PI_6);
    let (_, y2) = sine(400, 10.0, |t| {
        (1.0 - (-1.3 * t).exp()) * FRAC_PI_6 - 0.05 * t.sin()
    });
    let plot = LinePlot {
        title: "Pitch step, IMC-i".into(),
        x_label: "t (s)".into(),
        y_label: "theta (rad)".into(),
        series: vec![
            Series::new("linear Q_d", t.clone(), y1).with_style(LineStyle::Dashed),
            Series::new("JSBSim identified", t, y2),
        ],
        hlines: vec![RefLine::new(FRAC_PI_6, "reference pi/6")],
        vlines: vec![RefLine::new(5.0, "eta on")],
        ..LinePlot::default()
    };
    line_plot(&p, &plot).unwrap();
    let s = read_svg(&p);
    for needle in [
        "Pitch step, IMC-i",
        "t (s)",
        "theta (rad)",
        "linear Q_d",
        "JSBSim identified",
        "reference pi/6",
        "eta on",
    ] {
        assert!(s.contains(needle), "missing {needle:?}");
    }
    assert!(temp_files(dir.path()).is_empty());
}

#[test]
fn line_plot_log_x_and_nan_points() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("logx.svg");
    let w: Vec<f64> = (0..200)
        .map(|i| 10f64.powf(-1.0 + 3.0 * i as f64 / 199.0))
        .collect();
    let mut y: Vec<f64> = w.iter().map(|w| -20.0 * w.log10()).collect();
    y[10] = f64::NAN;
    y[20] = f64::INFINITY;
    let mut x = w.clone();
    x[30] = -1.0; // not drawable on a log axis: skipped
    let plot = LinePlot {
        title: "log x with NaN".into(),
        x_label: "omega (rad/s)".into(),
        y_label: "|L| (dB)".into(),
        x_log: true,
        series: vec![
            Series::new("L", x, y),
            Series::new("all NaN", vec![1.0, 2.0], vec![f64::NAN, f64::NAN]),
        ],
        ..LinePlot::default()
    };
    line_plot(&p, &plot).unwrap();
    let s = read_svg(&p);
    assert!(s.contains("all NaN (no finite data)"));
    assert!(!s.contains("NaN\""), "a NaN leaked into SVG coordinates");
}

#[test]
fn empty_inputs_are_errors_not_panics() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.svg");
    let mut plot = LinePlot {
        title: "t".into(),
        ..LinePlot::default()
    };
    let e = line_plot(&p, &plot).unwrap_err();
    assert!(
        matches!(e, ReportError::Plot { .. }) && e.to_string().contains("bad.svg"),
        "{e}"
    );
    plot.series = vec![Series::new("empty", vec![], vec![])];
    let e = line_plot(&p, &plot).unwrap_err();
    assert!(e.to_string().contains("'empty' has no points"), "{e}");
    plot.series = vec![Series::new("short", vec![1.0, 2.0], vec![1.0])];
    assert!(line_plot(&p, &plot).is_err());
    plot.series = vec![Series::new("nan", vec![1.0, 2.0], vec![f64::NAN; 2])];
    let e = line_plot(&p, &plot).unwrap_err();
    assert!(e.to_string().contains("no finite point"), "{e}");
    plot.series = vec![Series::new("ok", vec![1.0, 2.0], vec![1.0, 2.0])];
    plot.y_range = Some((1.0, f64::NAN));
    assert!(line_plot(&p, &plot).is_err());
    assert!(!p.exists(), "a failed plot must not leave a file");
}

#[test]
fn stacked_time_plot_panels() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("stacked.svg");
    let (t, th) = sine(500, 10.0, |t| FRAC_PI_6 * (1.0 - (-2.0 * t).exp()));
    let (_, q) = sine(500, 10.0, |t| FRAC_PI_3 * (-2.0 * t).exp());
    let (_, de) = sine(500, 10.0, |t| (0.3 * (-t).exp() - 0.1).clamp(-1.0, 1.0));
    let plot = StackedTimePlot {
        title: "Flight trace".into(),
        x_label: "t (s)".into(),
        panels: vec![
            Panel {
                y_label: "theta (rad)".into(),
                series: vec![Series::new("theta", t.clone(), th)],
                hlines: vec![RefLine::new(FRAC_PI_6, "reference")],
                ..Panel::default()
            },
            Panel {
                y_label: "q (rad/s)".into(),
                series: vec![Series::new("q", t.clone(), q)],
                ..Panel::default()
            },
            Panel {
                y_label: "elevon (-)".into(),
                series: vec![Series::new("command", t, de)],
                hlines: vec![RefLine::new(1.0, ""), RefLine::new(-1.0, "")],
                y_range: Some((-1.1, 1.1)),
            },
        ],
        vlines: vec![RefLine::new(4.0, "rho step")],
        ..StackedTimePlot::default()
    };
    stacked_time_plot(&p, &plot).unwrap();
    let s = read_svg(&p);
    for needle in [
        "Flight trace",
        "theta (rad)",
        "q (rad/s)",
        "elevon (-)",
        "command",
        "rho step",
    ] {
        assert!(s.contains(needle), "missing {needle:?}");
    }
    // plotters writes each text on its own line: count whole lines.
    let n = s.lines().filter(|l| l.trim() == "t (s)").count();
    assert_eq!(n, 1, "x label only under the last panel");
}

/// A first-order-plus-integrator loop with a delay, evaluated here only to
/// have realistic plot data (the report module itself never computes).
fn loop_response(w: f64) -> (f64, f64) {
    // L(jw) = 2 e^{-0.0632 jw} / (jw (1 + 0.1 jw))
    let mag = 2.0 / (w * (1.0 + (0.1 * w).powi(2)).sqrt());
    let ph = -std::f64::consts::FRAC_PI_2 - (0.1 * w).atan() - 0.0632 * w;
    (mag, ph)
}

#[test]
fn bode_plot_two_panels() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bode.svg");
    let w: Vec<f64> = (0..300)
        .map(|i| 10f64.powf(-1.0 + 3.0 * i as f64 / 299.0))
        .collect();
    let (mut mag, mut ph) = (Vec::new(), Vec::new());
    for &wi in &w {
        let (m, p) = loop_response(wi);
        mag.push(20.0 * m.log10());
        ph.push(p.to_degrees());
    }
    let mag2: Vec<f64> = mag.iter().map(|m| m + 6.0).collect();
    mag[5] = f64::NAN;
    let plot = BodePlot {
        title: "Open loop L(jw)".into(),
        curves: vec![
            BodeCurve {
                name: "nominal".into(),
                omega_rad_s: w.clone(),
                mag_db: mag,
                phase_deg: ph.clone(),
                ..BodeCurve::default()
            },
            BodeCurve {
                name: "gain x2".into(),
                omega_rad_s: w,
                mag_db: mag2,
                phase_deg: ph,
                style: LineStyle::Dashed,
                color: None,
            },
        ],
        vlines: vec![RefLine::new(1.9, "crossover")],
        ..BodePlot::default()
    };
    bode_plot(&p, &plot).unwrap();
    let s = read_svg(&p);
    for needle in [
        "Open loop L(jw)",
        "magnitude (dB)",
        "phase (deg)",
        "omega (rad/s)",
        "nominal",
        "gain x2",
        "crossover",
    ] {
        assert!(s.contains(needle), "missing {needle:?}");
    }
}

#[test]
fn nichols_chart_with_region_and_points() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("nichols.svg");
    let (mut ph, mut mag) = (Vec::new(), Vec::new());
    for i in 0..600 {
        let w = 10f64.powf(-1.0 + 3.0 * i as f64 / 599.0);
        let (m, a) = loop_response(w);
        mag.push(20.0 * m.log10());
        ph.push(a.to_degrees());
    }
    let ring: Vec<(f64, f64)> = (0..72)
        .map(|k| {
            let t = f64::from(k) * 5f64.to_radians();
            (-180.0 + 30.0 * t.cos(), 4.0 * t.sin())
        })
        .collect();
    let plot = NicholsPlot {
        title: "Nichols, IMC-s".into(),
        curves: vec![NicholsCurve {
            name: "L(jw)".into(),
            phase_deg: ph,
            mag_db: mag,
            ..NicholsCurve::default()
        }],
        regions: vec![NicholsRegion {
            name: "disk region".into(),
            phase_deg: ring.iter().map(|r| r.0).collect(),
            mag_db: ring.iter().map(|r| r.1).collect(),
            color: 3,
            filled: true,
        }],
        points: vec![NicholsPoint {
            name: "measured GM".into(),
            phase_deg: -180.0,
            mag_db: -6.0,
            color: 3,
            cross: true,
        }],
        ..NicholsPlot::default()
    };
    nichols_plot(&p, &plot).unwrap();
    let s = read_svg(&p);
    for needle in [
        "Nichols, IMC-s",
        "L(jw)",
        "disk region",
        "measured GM",
        "open-loop phase (deg)",
        "open-loop gain (dB)",
    ] {
        assert!(s.contains(needle), "missing {needle:?}");
    }
    // A region with mismatched vertices is an error naming it; no curves too.
    let mut bad = plot.clone();
    bad.regions[0].mag_db.pop();
    let e = nichols_plot(dir.path().join("bad.svg"), &bad).unwrap_err();
    assert!(e.to_string().contains("disk region"), "{e}");
    assert!(nichols_plot(dir.path().join("none.svg"), &NicholsPlot::default()).is_err());
    assert!(!dir.path().join("bad.svg").exists());
}

#[test]
fn nyquist_plot_with_unit_circle() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("nyquist.svg");
    let (mut re, mut im) = (Vec::new(), Vec::new());
    for i in 0..600 {
        let w = 10f64.powf(-1.0 + 3.0 * i as f64 / 599.0);
        let (m, ph) = loop_response(w);
        re.push(m * ph.cos());
        im.push(m * ph.sin());
    }
    let plot = NyquistPlot {
        title: "Nyquist, IMC-s".into(),
        curves: vec![NyquistCurve {
            name: "L(jw)".into(),
            re,
            im,
            ..NyquistCurve::default()
        }],
        mirror: true,
        ..NyquistPlot::default()
    };
    nyquist_plot(&p, &plot).unwrap();
    let s = read_svg(&p);
    for needle in [
        "Nyquist, IMC-s",
        "L(jw)",
        "critical point -1",
        "unit circle",
        "Re",
        "Im",
    ] {
        assert!(s.contains(needle), "missing {needle:?}");
    }
}

#[test]
fn heatmap_values_and_failed_cells() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("heatmap.svg");
    let speeds: Vec<f64> = (0..6).map(|i| 12.0 + 2.6 * i as f64).collect();
    let delays: Vec<f64> = (0..5).map(|j| 0.03 + 0.03 * j as f64).collect();
    let z: Vec<Vec<f64>> = delays
        .iter()
        .map(|d| {
            speeds
                .iter()
                .map(|v| {
                    if *d > 0.13 && *v < 15.0 {
                        f64::NAN
                    } else {
                        0.8 + 6.0 * d + 10.0 / v
                    }
                })
                .collect()
        })
        .collect();
    let plot = Heatmap {
        title: "Settling time, IMC-i".into(),
        x_label: "speed (m/s)".into(),
        y_label: "delay (s)".into(),
        x_values: speeds,
        y_values: delays,
        z,
        colorbar_label: "T_s (s)".into(),
        ..Heatmap::default()
    };
    heatmap(&p, &plot).unwrap();
    let s = read_svg(&p);
    for needle in [
        "Settling time, IMC-i",
        "speed (m/s)",
        "delay (s)",
        "T_s (s)",
        "fail",
        "14.6",
        "0.15",
    ] {
        assert!(s.contains(needle), "missing {needle:?}");
    }
    // 0.8 + 6*0.03 + 10/12 = 1.8133 -> "1.81" with 3 significant digits.
    assert!(s.contains("1.81"));

    // All-NaN grid: drawn (every run failed), not an error.
    let mut all_nan = plot.clone();
    for row in &mut all_nan.z {
        row.iter_mut().for_each(|v| *v = f64::NAN);
    }
    heatmap(dir.path().join("nan.svg"), &all_nan).unwrap();
    // Shape errors name the row.
    let mut bad = plot.clone();
    bad.z[2].pop();
    let e = heatmap(&p, &bad).unwrap_err();
    assert!(e.to_string().contains("row 2"), "{e}");
}

#[test]
fn histogram_and_scatter() {
    let dir = tempfile::tempdir().unwrap();
    // A deterministic spread of values (no RNG needed to test drawing).
    let values: Vec<f64> = (0..200)
        .map(|i| 0.08 + 0.02 * ((i as f64 * 0.7).sin() + (i as f64 * 0.13).cos()))
        .chain([f64::NAN, f64::INFINITY])
        .collect();
    let h = Histogram {
        title: "Delay margin".into(),
        x_label: "delay margin (s)".into(),
        values: values.clone(),
        bins: 20,
        vlines: vec![RefLine::new(0.085, "linear prediction")],
        ..Histogram::default()
    };
    histogram(dir.path().join("hist.svg"), &h).unwrap();
    let s = read_svg(&dir.path().join("hist.svg"));
    for needle in [
        "Delay margin",
        "delay margin (s)",
        "count",
        "linear prediction",
        "2 non-finite left out",
    ] {
        assert!(s.contains(needle), "missing {needle:?}");
    }
    assert!(histogram(
        dir.path().join("h0.svg"),
        &Histogram {
            bins: 0,
            ..h.clone()
        }
    )
    .is_err());
    let e = histogram(
        dir.path().join("h1.svg"),
        &Histogram {
            values: vec![f64::NAN],
            ..h.clone()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("no finite value"), "{e}");

    let sc = ScatterPlot {
        title: "Delay margin: JSBSim vs linear".into(),
        x_label: "linear (s)".into(),
        y_label: "nonlinear (s)".into(),
        series: vec![
            ScatterSeries {
                name: "identified".into(),
                points: values.iter().map(|&v| (v, v * 0.95 + 0.002)).collect(),
                color: None,
            },
            ScatterSeries {
                name: "physical".into(),
                points: values.iter().map(|&v| (v, v * 0.85)).collect(),
                color: None,
            },
        ],
        diagonal: true,
        ..ScatterPlot::default()
    };
    scatter(dir.path().join("scatter.svg"), &sc).unwrap();
    let s = read_svg(&dir.path().join("scatter.svg"));
    for needle in [
        "JSBSim vs linear",
        "linear (s)",
        "nonlinear (s)",
        "identified",
        "physical",
        "y = x",
    ] {
        assert!(s.contains(needle), "missing {needle:?}");
    }
}

/// All coordinates of `<polyline points="...">` elements in an SVG.
fn polyline_points(svg: &str) -> Vec<(f64, f64)> {
    svg.split("points=\"")
        .skip(1)
        .flat_map(|rest| {
            let body = rest.split('"').next().unwrap_or("");
            body.split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect::<Vec<(f64, f64)>>()
        })
        .collect()
}

#[test]
fn explicit_range_clips_lines_to_the_image() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("clip.svg");
    let (t, mut y) = sine(100, 1.0, |t| (6.0 * t).sin());
    y[50] = 1.0e6; // a divergence spike
    y[51] = -1.0e6;
    let plot = LinePlot {
        title: "clipped".into(),
        series: vec![Series::new("y", t, y)],
        y_range: Some((-1.5, 1.5)),
        ..LinePlot::default()
    };
    line_plot(&p, &plot).unwrap();
    let pts = polyline_points(&read_svg(&p));
    assert!(
        pts.len() > 50,
        "expected the curve's polylines, got {}",
        pts.len()
    );
    // Without clipping the spike would map ~1e8 px outside a 600 px image.
    for (x, y) in pts {
        assert!(
            (0.0..=900.0).contains(&x) && (0.0..=600.0).contains(&y),
            "({x}, {y})"
        );
    }
}

#[test]
fn stacked_panel_with_only_nan_is_drawn() {
    // A failed flight: the elevon trace is all NaN. The plot is still drawn
    // and says so in the legend.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("failed.svg");
    let (t, th) = sine(50, 2.0, |t| t);
    let plot = StackedTimePlot {
        title: "failed flight".into(),
        x_label: "t (s)".into(),
        panels: vec![
            Panel {
                y_label: "theta (rad)".into(),
                series: vec![Series::new("theta", t.clone(), th)],
                ..Panel::default()
            },
            Panel {
                y_label: "elevon (-)".into(),
                series: vec![Series::new("command", t, vec![f64::NAN; 50])],
                ..Panel::default()
            },
        ],
        ..StackedTimePlot::default()
    };
    stacked_time_plot(&p, &plot).unwrap();
    assert!(read_svg(&p).contains("command (no finite data)"));
    let e = stacked_time_plot(
        &p,
        &StackedTimePlot {
            panels: vec![Panel {
                y_label: "q (rad/s)".into(),
                ..Panel::default()
            }],
            ..plot.clone()
        },
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("panel 'q (rad/s)' has no series"),
        "{e}"
    );
}

#[test]
fn large_heatmap_thins_labels_and_drops_unreadable_text() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("big.svg");
    let nx = 60;
    let ny = 40;
    let plot = Heatmap {
        title: "big grid".into(),
        x_label: "speed (m/s)".into(),
        y_label: "delay (s)".into(),
        x_values: (0..nx).map(|i| 12.0 + 0.2 * i as f64).collect(),
        y_values: (0..ny).map(|j| 0.03 + 0.003 * j as f64).collect(),
        z: (0..ny)
            .map(|j| (0..nx).map(|i| (i * j) as f64 * 1.234_567).collect())
            .collect(),
        colorbar_label: "z".into(),
        ..Heatmap::default()
    };
    heatmap(&p, &plot).unwrap();
    let s = read_svg(&p);
    // Cells are ~10 px wide: values would need font sizes under 8 px, so
    // none is written (a value like 1.23 of row 1, column 1 must be absent).
    assert!(!s.lines().any(|l| l.trim() == "1.23"));
    // x tick labels thinned: fewer than one per column (and at least two).
    let x_ticks = plot
        .x_values
        .iter()
        .filter(|v| {
            s.lines()
                .any(|l| l.trim() == imcpitch::report::fmt_short(**v, 4))
        })
        .count();
    assert!((2..nx).contains(&x_ticks), "{x_ticks} of {nx} x labels");
}

#[test]
fn csv_appender_torn_inside_multiline_field() {
    // A failure reason with a newline (e.g. a JSBSim message): a crash can cut
    // the row right after that inner newline, so the file ends in '\n' but
    // the row is incomplete. It must be dropped, not read as a row.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("ml.csv");
    let mut app = CsvAppender::create(&p).unwrap();
    app.append(&run(0)).unwrap();
    drop(app);
    let good = fs::read(&p).unwrap();
    let mut bytes = good.clone();
    bytes.extend_from_slice(b"1,19.0,0.5,\"JSBSim: model diverged\n");
    fs::write(&p, &bytes).unwrap();
    let (_, rows) = CsvAppender::open_resume::<Run>(&p).unwrap();
    assert_eq!(rows, vec![run(0)]);
    assert_eq!(fs::read(&p).unwrap(), good);

    // A multi-line reason written completely survives a resume.
    let mut app = CsvAppender::open_resume::<Run>(&p).unwrap().0;
    let mut r = run(1);
    r.failure = "line one\nline two".into();
    app.append(&r).unwrap();
    drop(app);
    let (_, rows) = CsvAppender::open_resume::<Run>(&p).unwrap();
    assert_eq!(rows, vec![run(0), r]);
}

#[test]
fn csv_appender_complete_bad_row_is_an_error_not_dropped() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.csv");
    // The last row is complete (newline-terminated) but has a non-number in
    // a number column: corruption, reported with its row number.
    fs::write(
        &p,
        b"index,speed_m_s,settling_s,failure\n0,18,0,\n1,oops,0.5,\n",
    )
    .unwrap();
    let e = CsvAppender::open_resume::<Run>(&p).unwrap_err();
    assert!(matches!(e, ReportError::Resume { row: 2, .. }), "{e}");
    assert!(e.to_string().contains("bad.csv"), "{e}");
    // Nothing was truncated.
    assert!(fs::read_to_string(&p).unwrap().contains("oops"));
}

#[test]
fn csv_appender_rejects_rows_of_another_schema() {
    #[derive(Serialize, Deserialize)]
    struct Other {
        index: u64,
        speed_m_s: f64,
        settling_s: f64,
        failure: String,
        extra: f64,
    }
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("schema.csv");
    let mut app = CsvAppender::create(&p).unwrap();
    app.append(&run(0)).unwrap();
    drop(app);
    let before = fs::read(&p).unwrap();
    // Extra columns are ignored on reading, but appending rows with another
    // header would misalign the file: refused before anything is written.
    let (mut app, rows) = CsvAppender::open_resume::<Run>(&p).unwrap();
    assert_eq!(rows.len(), 1);
    let e = app
        .append(&Other {
            index: 1,
            speed_m_s: 1.0,
            settling_s: 1.0,
            failure: String::new(),
            extra: 2.0,
        })
        .unwrap_err();
    assert!(matches!(e, ReportError::HeaderMismatch { .. }), "{e}");
    assert_eq!(fs::read(&p).unwrap(), before);
}

#[test]
fn tick_labels_have_no_rounding_residue() {
    // Symmetric ranges put a computed tick at (almost) zero; the label must
    // read "0", not 5.55e-17.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("ticks.svg");
    let (t, y) = sine(200, 3.0, |t| 0.3 * (2.0 * t).sin());
    let plot = LinePlot {
        title: "ticks".into(),
        series: vec![Series::new("y", t, y)],
        x_range: Some((-0.3, 2.7)),
        y_range: Some((-0.3, 0.3)),
        ..LinePlot::default()
    };
    line_plot(&p, &plot).unwrap();
    let s = read_svg(&p);
    assert!(!s.contains("e-1"), "tick label with a rounding residue");
    assert!(s.lines().any(|l| l.trim() == "0"));
}

/// The `x` attribute of the `<text>` element whose content is `needle`.
fn text_x(svg: &str, needle: &str) -> Option<f64> {
    svg.split("<text").skip(1).find_map(|el| {
        let (attrs, rest) = el.split_once('>')?;
        let content = rest.split("</text>").next()?.trim();
        if content != needle {
            return None;
        }
        let x = attrs.split("x=\"").nth(1)?.split('"').next()?;
        x.parse().ok()
    })
}

#[test]
// Regression test from issue 10.
fn stacked_legends_sit_outside_the_data() {
    // Issue 10: the single-flight plots' legends covered data (the paper case
    // between 4 and 7 s). Data that reach every corner of every panel leave
    // no free corner: the legend must go right of the plotting area, beyond
    // every drawn point.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("legends.svg");
    let (t, a) = sine(2000, 10.0, |t| (40.0 * t).sin());
    let (_, b) = sine(2000, 10.0, |t| (37.0 * t).cos());
    let panel = |label: &str, name_a: &str, name_b: &str| Panel {
        y_label: label.into(),
        series: vec![
            Series::new(name_a, t.clone(), a.clone()),
            Series::new(name_b, t.clone(), b.clone()).with_style(LineStyle::Dashed),
        ],
        ..Panel::default()
    };
    let plot = StackedTimePlot {
        title: "legend placement".into(),
        x_label: "t (s)".into(),
        panels: vec![
            panel(
                "theta (deg)",
                "probe theta aircraft",
                "probe theta regulated",
            ),
            panel("q (deg/s)", "probe q", "probe q measured"),
        ],
        vlines: vec![RefLine::new(4.5, "probe rho")],
        ..StackedTimePlot::default()
    };
    stacked_time_plot(&p, &plot).unwrap();
    let svg = read_svg(&p);
    let max_x = polyline_points(&svg)
        .iter()
        .map(|(x, _)| *x)
        .fold(f64::NEG_INFINITY, f64::max);
    for name in [
        "probe theta aircraft",
        "probe theta regulated",
        "probe q",
        "probe q measured",
        "probe rho",
    ] {
        let x = text_x(&svg, name).unwrap_or_else(|| panic!("legend entry {name:?} missing"));
        assert!(
            x > max_x,
            "legend {name:?} at x = {x} overlaps data drawn up to x = {max_x}"
        );
    }
}

/// The headless browser of this machine, if there is one (`.ci/run`
/// installs Debian's chromium).
fn headless_browser() -> Option<&'static str> {
    ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|b| {
            std::process::Command::new(b)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
}

/// Issue 21, item 5: one self-contained `report.html` per campaign, opened
/// from its folder in a real headless browser: the page parses to the
/// summary's tables and every plot of the campaign inline (as many `svg`
/// elements as the campaign wrote plots), with nothing fetched beside it.
/// Skipped, saying so, where no chromium is installed.
#[test]
// Regression test from issue 21.
fn report_html_opens_in_a_headless_browser_with_every_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = tmp.path().join("r.toml");
    fs::write(
        &spec,
        "name = \"html\"\nseed = 7\nsampling = \"grid\"\nschemes = [\"imc-i\"]\nplants = [\"linear\"]\n\
         [flight]\nscenario = \"small\"\nduration_s = 4.0\n[dispersions]\ndelay_s = { values = [0.04, 0.1] }\n\
         speed_m_s = { values = [15.0, 18.0] }\n[margins]\nenabled = true\nprobe_duration_s = 5.0\n\
         gain_iterations = 2\ndelay_iterations = 3\nfrequency_points = 3\n",
    )
    .unwrap();
    let out = tmp.path().join("c");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_imcpitch"))
        .args([
            "campaign",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "-q",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svgs = fs::read_dir(&out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "svg")
        })
        .count();
    assert!(svgs > 10, "{svgs} plots");
    let page = fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(page.matches("<svg").count(), svgs, "every plot inline");
    assert!(!page.contains("src=") && !page.contains("<link") && !page.contains("<script"));
    let Some(browser) = headless_browser() else {
        eprintln!(
            "SKIPPED report_html_opens_in_a_headless_browser: no chromium on this machine \
             (apt-get install chromium; .ci/run installs it)"
        );
        return;
    };
    // Opened from the folder as a file:// page, the DOM after loading.
    let url = format!("file://{}", out.join("report.html").display());
    let profile = tmp.path().join("profile");
    let o = std::process::Command::new("timeout")
        .arg("120")
        .arg(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-dev-shm-usage",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(["--dump-dom", &url])
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{browser}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(
        dom.matches("<svg").count(),
        svgs,
        "the browser's DOM holds every figure"
    );
    assert!(dom.matches("<table>").count() >= 3, "the summary's tables");
    assert!(dom.contains("Campaign <code>html</code>"), "the title");
}

/// Issue 21, item 10: outputs are never written through a symbolic link
/// nor renamed over anything but a regular file: `--out /dev/null` run as
/// root turned the device into a regular file; a link planted at an
/// output's name (a lock, a partial CSV) redirected the write.
#[cfg(unix)]
#[test]
// Regression test from issue 21.
fn outputs_never_replace_a_symlink_or_a_device() {
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim");
    fs::write(&victim, b"precious").unwrap();
    let link = dir.path().join("out.json");
    std::os::unix::fs::symlink(&victim, &link).unwrap();
    let e = write_atomic(&link, b"{}").unwrap_err().to_string();
    assert!(e.contains("symbolic link"), "{e}");
    assert!(CsvAppender::create(&link).is_err());
    let mut set = FileSet::new(dir.path()).unwrap();
    write_atomic(set.path("out.json"), b"{}").unwrap();
    assert!(set.commit().is_err());
    assert_eq!(fs::read(&victim).unwrap(), b"precious");
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    if Path::new("/dev/null").exists() {
        let e = write_atomic("/dev/null", b"x").unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{e}");
        assert!(!fs::metadata("/dev/null").unwrap().is_file());
    }
    // The campaign lock refuses a link too.
    let cdir = dir.path().join("c");
    fs::create_dir(&cdir).unwrap();
    std::os::unix::fs::symlink(&victim, cdir.join("campaign.lock")).unwrap();
    assert!(imcpitch::campaign::FolderLock::acquire(&cdir, "test").is_err());
    assert_eq!(fs::read(&victim).unwrap(), b"precious");
}

/// Issue 21, item 5: the markers of one Bode diagram (crossovers, the
/// phase crossing) are told apart: each vertical line has its own colour,
/// in the plot and in the legend (they shared one black dotted style).
#[test]
// Regression test from issue 21.
fn bode_markers_have_distinct_colours() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bode.svg");
    let w: Vec<f64> = (0..100)
        .map(|i| 10f64.powf(-1.0 + 2.0 * i as f64 / 99.0))
        .collect();
    let plot = BodePlot {
        title: "markers".into(),
        curves: vec![BodeCurve {
            name: "L".into(),
            omega_rad_s: w.clone(),
            mag_db: w.iter().map(|x| -20.0 * x.log10()).collect(),
            phase_deg: w.iter().map(|x| -90.0 - 10.0 * x).collect(),
            ..BodeCurve::default()
        }],
        vlines: vec![
            RefLine::new(1.0, "predicted crossover"),
            RefLine::new(1.1, "measured crossover"),
            RefLine::new(3.0, "-180 deg crossing"),
        ],
        ..BodePlot::default()
    };
    bode_plot(&p, &plot).unwrap();
    let s = read_svg(&p);
    let colours: std::collections::BTreeSet<&str> = ["#1E1E1E", "#B22222", "#0052A5"]
        .into_iter()
        .filter(|c| s.contains(c))
        .collect();
    assert_eq!(colours.len(), 3, "{colours:?}");
}

/// Issue 21, item 5: a histogram of two values counts in whole numbers
/// (its count axis had ticks at 0.2, 0.4).
#[test]
// Regression test from issue 21.
fn histogram_counts_have_whole_ticks() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("h.svg");
    histogram(
        &p,
        &Histogram {
            title: "two".into(),
            x_label: "x".into(),
            values: vec![10.0, 20.0],
            bins: 5,
            ..Histogram::default()
        },
    )
    .unwrap();
    let s = read_svg(&p);
    let labels: Vec<&str> = s.lines().map(str::trim).collect();
    for bad in ["0.2", "0.4", "0.5", "0.6", "0.8"] {
        assert!(!labels.contains(&bad), "tick {bad} on a count axis");
    }
    assert!(labels.contains(&"1"), "a whole tick");
}
