//! The catalogue coverage (issue 20, item 4), driven by
//! `scripts/catalogue-coverage.sh`:
//!
//! - `catalogue_coverage --list [--edges]`: one line per point to fly,
//!   `MODEL SPEED_M_S` (every aircraft of [`CRUISE_POINTS`] at its cruise;
//!   with `--edges` also at both edges of its envelope);
//! - `catalogue_coverage --one MODEL SPEED_M_S`: flies that point
//!   ([`run_point`]) and prints its row as one line, `CLASS<TAB>LEVEL<TAB>`
//!   and the row's Markdown (`LEVEL`: 0 not served, 1 derived and flown but
//!   its margins not measured, 2 margins measured in the nonlinear loop) (the script runs each point in its own process,
//!   under a time limit);
//! - `catalogue_coverage --table ROWS`: the Markdown table of those lines,
//!   with the totals per class, on standard output.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use imcpitch::aircraft::cruise::{CruisePoint, CRUISE_POINTS, NOT_FIXED_WING};
use imcpitch::experiment::catalogue::{run_point, CoverageRow};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("--list") => {
            let edges = args.iter().any(|a| a == "--edges");
            for p in CRUISE_POINTS {
                println!("{} {:?}", p.model, p.speed_m_s);
                if edges {
                    let (lo, hi) = p.envelope_m_s();
                    println!("{} {lo:?}", p.model);
                    println!("{} {hi:?}", p.model);
                }
            }
        }
        Some("--one") if args.len() == 3 => {
            let Some(p) = CruisePoint::of(&args[1]) else {
                eprintln!("{} is not in the cruise table", args[1]);
                std::process::exit(2);
            };
            let Ok(speed) = args[2].parse::<f64>() else {
                eprintln!("speed {} is not a number", args[2]);
                std::process::exit(2);
            };
            let r = run_point(p, speed);
            println!("{}\t{}\t{}", r.class, level(&r), md_row(&r));
        }
        Some("--table") if args.len() == 2 => {
            let text = std::fs::read_to_string(&args[1]).unwrap_or_else(|e| {
                eprintln!("cannot read {}: {e}", args[1]);
                std::process::exit(2);
            });
            let mut rows = Vec::new();
            for l in text.lines().filter(|l| !l.trim().is_empty()) {
                let mut parts = l.splitn(3, '\t');
                match (parts.next(), parts.next(), parts.next()) {
                    (Some(c), Some(s @ ("0" | "1" | "2")), Some(md)) => {
                        rows.push((c, s.parse().unwrap_or(0), md))
                    }
                    _ => {
                        eprintln!("{}: not a row of --one: {l}", args[1]);
                        std::process::exit(2);
                    }
                }
            }
            print!("{}", table(&rows));
        }
        _ => {
            eprintln!(
                "usage: catalogue_coverage --list [--edges] | --one MODEL SPEED_M_S | --table ROWS"
            );
            std::process::exit(2);
        }
    }
}

/// A number, `inf` beyond a search bound, `-` when not measured.
fn f(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else if v.is_infinite() {
        "inf".into()
    } else {
        "-".into()
    }
}

/// How far a point got: 0 not served, 1 derived and flown with its margins
/// not measured (saturated, hysteresis, a failed probe, or no loss of
/// stability within the probes' bound), 2 margins measured.
fn level(r: &CoverageRow) -> u8 {
    if r.failure.is_some() {
        0
    } else if r.margins_status == "measured" && r.dm_s.1.is_finite() {
        2
    } else {
        1
    }
}

/// One point's Markdown row (the header is [`table`]'s).
fn md_row(r: &CoverageRow) -> String {
    format!(
        "| {} | {} | {:.1} | {:.0} | {} | {} | {} | {} | {} / {} | {} / {} | {} / {} | {} / {} | {} | {} | {} |",
        r.model,
        r.class,
        r.speed_m_s,
        r.altitude_m,
        r.failure
            .as_deref()
            .map_or("derived".to_string(), |e| e.replace('|', "/").replace('\n', " ")),
        r.trim,
        f(r.gamma_rad.to_degrees(), 2),
        r.model_text,
        f(r.fit_error.0, 2),
        f(r.fit_error.1, 2),
        f(r.rates_hz.0, 0),
        f(r.rates_hz.1, 0),
        f(r.dm_s.0, 4),
        f(r.dm_s.1, 4),
        f(r.gm_up_db.0, 2),
        f(r.gm_up_db.1, 2),
        if r.margins_status.is_empty() { "-" } else { &r.margins_status },
        f(r.derive_s, 1),
        f(r.margins_s, 1),
    )
}

/// The coverage table of `(class, level, row)` lines (module docs).
fn table(rows: &[(&str, u8, &str)]) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "| aircraft | class | V m/s | alt m | result | trim (method, iterations, residual) | gamma deg | derived model | fit dB / deg | rates Hz | DM ls / nl s | GM ls / nl dB | margins | derive s | margins s |"
    );
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    // class -> (points, derived and flown, margins measured)
    let mut totals: BTreeMap<&str, (usize, usize, usize)> = BTreeMap::new();
    for (class, level, row) in rows {
        let t = totals.entry(class).or_default();
        t.0 += 1;
        t.1 += usize::from(*level >= 1);
        t.2 += usize::from(*level == 2);
        let _ = writeln!(md, "{row}");
    }
    let _ = writeln!(
        md,
        "\n| class | points | derived and flown | margins measured in the nonlinear loop |\n|---|---|---|---|"
    );
    let (mut n, mut d, mut m) = (0, 0, 0);
    for (c, (points, derived, measured)) in &totals {
        let _ = writeln!(md, "| {c} | {points} | {derived} | {measured} |");
        n += points;
        d += derived;
        m += measured;
    }
    let _ = writeln!(md, "| all | {n} | {d} | {m} |");
    let _ = writeln!(
        md,
        "\nNot fixed-wing aircraft (not flown): {}.",
        NOT_FIXED_WING
            .iter()
            .map(|(m, what)| format!("{m} ({what})"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    md
}
