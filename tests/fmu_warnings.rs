//! A model warning raised during a run (altitude above the atmosphere model's range) reaches
//! the master's logger once, as fmi2Warning, and the run continues.

mod fmu_common;

use fmi::fmi2::instance::{CoSimulation, Common};
use fmu_common::{fmu, messages};
use sixdof::sim::scenario;
use std::ffi::CString;

#[test]
fn altitude_above_the_atmosphere_is_logged_once_as_a_warning() {
    // Case 6B's sphere and MET on an orbit reaching ~3 000 km (MET's range ends at 2 500 km).
    let mut sc = scenario::case("6B").unwrap();
    sc.orbit.velocity_j2000_m_s = [140.0, -8_100.0, 1_570.0];
    sc.run.duration_s = 3_600.0;
    let dir = std::env::temp_dir().join(format!("sixdof-fmu-warn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("high-6B.toml");
    std::fs::write(&path, sc.to_toml()).unwrap();

    let f = fmu();
    let name = "warn-high-orbit";
    let mut inst = f.instantiate(name, false).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    inst.set_string(
        &[f.vr("scenarioFile").unwrap()],
        &[CString::new(path.to_str().unwrap()).unwrap()],
    )
    .unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    let mut t = 0.0;
    while t < 3_600.0 {
        inst.do_step(t, 60.0, true).unwrap();
        t += 60.0;
    }
    let alt = f.vr("altitudeMsl_m").unwrap();
    let mut v = [0.0];
    inst.get_real(&[alt], &mut v).unwrap();
    let logged = messages(name);
    let warnings: Vec<_> = logged
        .iter()
        .filter(|m| m.message.contains("above the atmosphere model's range"))
        .collect();
    assert_eq!(warnings.len(), 1, "{logged:#?}");
    assert_eq!(warnings[0].level, log::Level::Warn);
    assert!(
        warnings[0].message.starts_with("fmi2DoStep: t = "),
        "{}",
        warnings[0].message
    );
    std::fs::remove_dir_all(&dir).ok();
}
