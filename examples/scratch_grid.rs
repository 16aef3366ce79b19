use imcpitch::autopilot::{Autopilot, AutopilotConfig};
use imcpitch::design::structure::loop_at_plant_input;
use imcpitch::design::{design_scheme, models::identified_qd, DesignParameters, Scheme};
use imcpitch::flight::{sampled_loop, JsbsimConfig, JsbsimPlant};
use imcpitch::lti::{all_margins, FractionalDelay, SampledSearch};

fn main() {
    let qd = identified_qd().unwrap();
    let design = design_scheme(Scheme::ImcI, &qd, &DesignParameters::default()).unwrap();
    for i in 0..8 {
        let v = 12.0 + 13.0 * i as f64 / 7.0;
        let cfg = JsbsimConfig {
            speed_m_s: v,
            ..JsbsimConfig::default()
        };
        let mut p = JsbsimPlant::new(&cfg).unwrap();
        let g = p.linearisation().unwrap();
        println!(
            "v {v:.3} poles {:?}",
            g.poles()
                .unwrap()
                .iter()
                .map(|c| format!("{:.3}{:+.3}j", c.re, c.im))
                .collect::<Vec<_>>()
        );
        for j in 0..7 {
            let d = 0.03 + 0.02 * j as f64;
            let mut ap = Autopilot::new(&design, &AutopilotConfig::default()).unwrap();
            let sl = sampled_loop(&mut ap, &g, d, FractionalDelay::ExactZoh, 0.001).unwrap();
            let t = std::time::Instant::now();
            let m = sl.margins(&SampledSearch::default()).unwrap();
            let el = t.elapsed().as_secs_f64();
            let lp = all_margins(
                &loop_at_plant_input(&design, &g.with_delay(d).unwrap()),
                0.02,
                400.0,
            )
            .unwrap();
            let up = lp
                .phase_crossovers
                .iter()
                .filter(|p| p.gain_margin > 1.0)
                .map(|p| p.gain_margin_db)
                .fold(f64::INFINITY, f64::min);
            println!("  d {d:.2}: ls gm {:.4} @{:.2} low {:.3} @{:.2} dm {:.4} @{:.2} pm {:.2} wc {:.3} | lp gm {:.4} dm {:.4} pm {:.2} wc {:.3} | nom rad {:.5} drift {:.4} | {:.2}s",
                m.gm_up_db, m.gm_up_omega_rad_s, m.gm_low_db, m.gm_low_omega_rad_s, m.dm_s, m.dm_omega_rad_s, m.pm_deg, m.wc_rad_s,
                up, lp.delay_margin_s, lp.phase_margin_deg, lp.w_gc_rad_s, m.nominal.oscillatory_radius, m.nominal.drift_per_s, el);
        }
    }
}
