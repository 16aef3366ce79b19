//! The seeded model family (issue 20) matched and flown, one Markdown row
//! per member: `cargo run --release --example vehicle_family -- SEED N [OUT.md]`
//! (scripts/vehicle-family.sh); `FAMILY_MEMBER=K` flies member K alone.
//!
//! `... -- --core SEED N` is the CI check: N members drawn over the served
//! core of the class ([`SERVED_CORE`]), flown side by side on the rayon
//! pool, each held to [`check_member`]'s checks; a table on standard
//! output, and exit status 1 when a member fails.

use std::fmt::Write as _;

use imcpitch::aircraft::family::{draw, draw_in, SERVED_CORE};
use imcpitch::experiment::family::{check_member, run_member};
use rayon::prelude::*;

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let core = args.first().is_some_and(|a| a == "--core");
    if core {
        args.remove(0);
    }
    let seed: u64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(20);
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(24);
    let work = std::env::temp_dir().join(format!("imcpitch-family-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&work);
    if core {
        let failed = core_check(seed, n, &work);
        let _ = std::fs::remove_dir_all(&work);
        std::process::exit(if failed { 1 } else { 0 });
    }
    let out = args.get(2).cloned();
    let mut md = String::new();
    let _ = writeln!(md, "| # | w rad/s | zeta | zero rad/s | V m/s | delay s | result | hypotheses | airframe | element | match dB / deg | DM lq / ls / nl s | GM lq / ls / nl dB | status | match s | margins s |");
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    // Each member's row is written as it completes (the file is rewritten
    // with the rows so far), so an interrupted run keeps what it measured.
    let mut served = 0;
    // `FAMILY_MEMBER=K` flies member K of the family alone.
    let only: Option<usize> = std::env::var("FAMILY_MEMBER")
        .ok()
        .and_then(|s| s.parse().ok());
    let members: Vec<_> = draw(seed, n)
        .into_iter()
        .filter(|m| only.is_none_or(|k| m.index == k))
        .collect();
    let n = members.len();
    for (done, m) in members.iter().enumerate() {
        eprintln!(
            "member {}: w {:.2} rad/s, zeta {:.3}, zero {:+.2} rad/s, {:.1} m/s, delay {:.3} s",
            m.index, m.omega_rad_s, m.zeta, m.zero_rad_s, m.speed_m_s, m.delay_s
        );
        if only.is_some() {
            eprintln!("{}", m.vehicle_toml());
        }
        let r = run_member(m, &work);
        eprintln!(
            "member {}: {}",
            m.index,
            r.failure.as_deref().unwrap_or("served")
        );
        if r.failure.is_none() {
            served += 1;
        }
        let _ = writeln!(
            md,
            "| {} | {:.2} | {:.3} | {:+.2} | {:.1} | {:.3} | {} | {} | {} | {} | {:.2} / {:.2} | {:.4} / {:.4} / {:.4} | {:.2} / {:.2} / {:.2} | {} | {:.1} | {:.1} |",
            m.index, m.omega_rad_s, m.zeta, m.zero_rad_s, m.speed_m_s, m.delay_s,
            r.failure.as_deref().map_or("served".to_string(), |f| f.replace('|', "/")),
            r.hypotheses.join(", "),
            if r.searched { "searched" } else { "default" },
            r.element.as_deref().unwrap_or("-"),
            r.match_error.0, r.match_error.1,
            r.lq_dm_s, r.ls_dm_s, r.nl_dm_s,
            r.gm_up_db[0], r.gm_up_db[1], r.gm_up_db[2],
            r.margins_status, r.match_s, r.margins_s
        );
        let tail = if done + 1 == n {
            format!("\n{served} of {n} members served (seed {seed}).\n")
        } else {
            format!(
                "\n{served} of {} members served so far (seed {seed}, {n} drawn).\n",
                done + 1
            )
        };
        match &out {
            Some(f) => std::fs::write(f, format!("{md}{tail}")).expect("write the table"),
            None if done + 1 == n => print!("{md}{tail}"),
            None => {}
        }
    }
    let _ = std::fs::remove_dir_all(&work);
}

/// The CI check over the served core (module docs); true when a member
/// failed.
fn core_check(seed: u64, n: usize, work: &std::path::Path) -> bool {
    let members = draw_in(&SERVED_CORE, seed, n);
    let checks: Vec<_> = members.par_iter().map(|m| check_member(m, work)).collect();
    println!(
        "| # | w rad/s | zeta | zero rad/s | V m/s | delay s | match dB / deg | DM ls / nl s | GM ls / nl dB | linear model: DM err s / GM err dB | match s | result |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut failed = 0;
    for (m, c) in members.iter().zip(&checks) {
        let r = &c.row;
        println!(
            "| {} | {:.2} | {:.3} | {:+.2} | {:.1} | {:.3} | {:.2} / {:.2} | {:.4} / {:.4} | {:.2} / {:.2} | {:+.1e} / {:+.1e} | {:.1} | {} |",
            m.index, m.omega_rad_s, m.zeta, m.zero_rad_s, m.speed_m_s, m.delay_s,
            r.match_error.0, r.match_error.1, r.ls_dm_s, r.nl_dm_s,
            r.gm_up_db[1], r.gm_up_db[2], c.linear_dm_err_s, c.linear_gm_err_db,
            r.match_s,
            if c.failures.is_empty() { "pass".to_string() } else { c.failures.join("; ").replace('|', "/") },
        );
        if !c.failures.is_empty() {
            failed += 1;
        }
    }
    println!(
        "\n{} of {n} members of the served core pass (seed {seed}).",
        n - failed
    );
    failed > 0
}
