use imcpitch::autopilot::{Autopilot, AutopilotConfig};
use imcpitch::design::{design_scheme, models::identified_qd, DesignParameters, Scheme};
use imcpitch::flight::{sampled_loop, JsbsimConfig, JsbsimPlant};
use imcpitch::lti::FractionalDelay;

fn main() {
    let qd = identified_qd().unwrap();
    let design = design_scheme(Scheme::ImcI, &qd, &DesignParameters::default()).unwrap();
    let mut ap = Autopilot::new(&design, &AutopilotConfig::default()).unwrap();
    let law = ap.linear_law().unwrap();
    let ev = law.a().complex_eigenvalues();
    let mut e: Vec<_> = ev
        .iter()
        .filter(|z| (z.norm() - 1.0).abs() < 1e-2)
        .collect();
    e.sort_by(|a, b| a.re.total_cmp(&b.re));
    println!("controller order {} eig near circle {:?}", law.order(), e);
    for b in &design.blocks.specs() {
        println!("block {} {:?}", b.name, b.time_constant_form);
    }
    let cfg = JsbsimConfig {
        speed_m_s: 21.2857,
        ..JsbsimConfig::default()
    };
    let mut p = JsbsimPlant::new(&cfg).unwrap();
    let g = p.linearisation().unwrap();
    println!("plant {:?} zeros {:?}", g, g.zeros().unwrap());
    let sl = sampled_loop(&mut ap, &g, 0.11, FractionalDelay::ExactZoh, 0.001).unwrap();
    for k in [1.0, 0.6, 0.437, 0.3] {
        let psi = sl.monodromy(k, 0.0).unwrap();
        let ev = psi.complex_eigenvalues();
        let mut e: Vec<_> = ev
            .iter()
            .filter(|z| z.norm() > 0.99)
            .map(|z| (z.norm() - 1.0, z.arg()))
            .collect();
        e.sort_by(|a, b| b.0.total_cmp(&a.0));
        println!("k {k}: {:?}", &e[..e.len().min(6)]);
    }
}
