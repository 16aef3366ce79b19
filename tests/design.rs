//! Integration tests of `design`: IMC properties, model versions, bad input.

use imcpitch::design::imc::{factorize, imc_controller, imc_filter, simc_pi_integrating};
use imcpitch::design::models::{identified_qd, model_version, ModelVersion};
use imcpitch::design::schemes::{design_all, Scheme};
use imcpitch::lti::{FreqResponse, TransferFunction};

#[test]
fn print_designs() {
    let qd = identified_qd().unwrap();
    for v in ModelVersion::ALL {
        let g = model_version(&qd, v).unwrap();
        println!("{v}: {}", g.time_constant_form());
    }
    for d in design_all(&qd).unwrap() {
        println!("== {}", d.scheme);
        for b in d.blocks.specs() {
            println!("  {} = {}", b.name, b.time_constant_form);
        }
        for (n, t) in &d.extra {
            println!("  [{n}] = {}", t.time_constant_form());
        }
        println!("  {:?}", d.parameters);
    }
}
