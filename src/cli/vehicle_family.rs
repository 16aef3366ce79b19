//! `imcpitch vehicle-family`: the seeded model family of issue 20, each
//! member matched and flown ([`imcpitch::experiment::family`]), one Markdown
//! row per member (`--out OUT.md`, rewritten as each row completes, so an
//! interrupted run keeps what it measured; else standard output at the
//! end); `--member K` flies member K alone and prints its vehicle file
//! (scripts/vehicle-family.sh).
//!
//! `--core` is the CI check: `--members N` drawn over the served core of the
//! class ([`SERVED_CORE`]), flown side by side on the rayon pool, each held
//! to [`check_member`]'s checks; a table on standard output, and exit status
//! 1 when a member fails.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use imcpitch::aircraft::family::{draw, draw_in, SERVED_CORE};
use imcpitch::experiment::family::{check_member, run_member};
use imcpitch::report::write_atomic;
use rayon::prelude::*;

/// Arguments of `imcpitch vehicle-family`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Seed of the family's draw.
    #[arg(long, default_value_t = 20)]
    seed: u64,
    /// Members drawn.
    #[arg(long, default_value_t = 24)]
    members: usize,
    /// The CI check: the members drawn over the served core of the class,
    /// each matched, flown and refereed; exit status 1 when one fails.
    #[arg(long)]
    core: bool,
    /// Fly member K of the family alone (and print its vehicle file).
    #[arg(long, conflicts_with = "core")]
    member: Option<usize>,
    /// The Markdown table, rewritten as each member completes.
    #[arg(long, conflicts_with = "core")]
    out: Option<PathBuf>,
}

/// Runs `imcpitch vehicle-family`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let (seed, n) = (args.seed, args.members);
    if n == 0 {
        anyhow::bail!("vehicle-family --members must be at least 1");
    }
    let work = tempfile::Builder::new()
        .prefix("imcpitch-family-")
        .tempdir()?;
    if args.core {
        let failed = core_check(seed, n, work.path());
        return Ok(if failed {
            ExitCode::from(1)
        } else {
            ExitCode::SUCCESS
        });
    }
    let mut md = String::new();
    let _ = writeln!(md, "| # | w rad/s | zeta | zero rad/s | V m/s | delay s | result | hypotheses | airframe | element | match dB / deg | DM lq / ls / nl s | GM lq / ls / nl dB | status | match s | margins s |");
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let mut served = 0;
    let members: Vec<_> = draw(seed, n)
        .into_iter()
        .filter(|m| args.member.is_none_or(|k| m.index == k))
        .collect();
    if members.is_empty() {
        anyhow::bail!(
            "vehicle-family --member {}: the family has members 0..{n}",
            args.member.unwrap_or(0)
        );
    }
    let n = members.len();
    for (done, m) in members.iter().enumerate() {
        errln!(
            "member {}: w {:.2} rad/s, zeta {:.3}, zero {:+.2} rad/s, {:.1} m/s, delay {:.3} s",
            m.index,
            m.omega_rad_s,
            m.zeta,
            m.zero_rad_s,
            m.speed_m_s,
            m.delay_s
        );
        if args.member.is_some() {
            errln!("{}", m.vehicle_toml());
        }
        let r = run_member(m, work.path());
        errln!(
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
        match &args.out {
            Some(f) => write_atomic(f, format!("{md}{tail}").as_bytes())?,
            None if done + 1 == n => out!("{md}{tail}"),
            None => {}
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The CI check over the served core (module docs); true when a member
/// failed.
fn core_check(seed: u64, n: usize, work: &std::path::Path) -> bool {
    let members = draw_in(&SERVED_CORE, seed, n);
    let checks: Vec<_> = members.par_iter().map(|m| check_member(m, work)).collect();
    outln!(
        "| # | w rad/s | zeta | zero rad/s | V m/s | delay s | match dB / deg | DM ls / nl s | GM ls / nl dB | linear model: DM err s / GM err dB | match s | result |"
    );
    outln!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut failed = 0;
    for (m, c) in members.iter().zip(&checks) {
        let r = &c.row;
        outln!(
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
    outln!(
        "\n{} of {n} members of the served core pass (seed {seed}).",
        n - failed
    );
    failed > 0
}
