//! The seeded model family (issue 20) matched and flown, one Markdown row
//! per member: `cargo run --release --example vehicle_family -- SEED N [OUT.md]`
//! (scripts/vehicle-family.sh).

use std::fmt::Write as _;

use imcpitch::aircraft::family::draw;
use imcpitch::experiment::family::run_member;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seed: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(24);
    let out = args.get(3).cloned();
    let work = std::env::temp_dir().join(format!("imcpitch-family-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&work);
    let mut md = String::new();
    let _ = writeln!(md, "| # | w rad/s | zeta | zero rad/s | V m/s | delay s | result | hypotheses | airframe | element | match dB / deg | DM lq / ls / nl s | GM lq / ls / nl dB | status | match s | margins s |");
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    // Each member's row is written as it completes (the file is rewritten
    // with the rows so far), so an interrupted run keeps what it measured.
    let mut served = 0;
    let members = draw(seed, n);
    for (done, m) in members.iter().enumerate() {
        eprintln!(
            "member {}: w {:.2} rad/s, zeta {:.3}, zero {:+.2} rad/s, {:.1} m/s, delay {:.3} s",
            m.index, m.omega_rad_s, m.zeta, m.zero_rad_s, m.speed_m_s, m.delay_s
        );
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
