//! The packaged FMU, driven by the Rust master, reproduces the in-process library run bit for
//! bit at every output row: case 2 (8 h), and the cases with scheduled loads (9A–9D, 6C, 6D)
//! with the loads applied through the FMU inputs by the master, compared with the library's
//! internal schedule.

mod fmu_common;

use sixdof::fmi2::master::{run_case_through_fmu, FmuRunOptions, ScenarioSource};
use sixdof::sim::outputs::{all_columns, Outputs};
use sixdof::sim::scenario;
use sixdof::sim::simulation::{DataDir, Simulation};

fn library_rows(case: &str) -> Vec<Outputs> {
    let sc = scenario::case(case).unwrap();
    let mut sim = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap();
    sim.run(|_| {}).unwrap()
}

/// Bitwise equality of every column of every row (NaN equals NaN of the same bits).
fn assert_bit_identical(case: &str, fmu: &[Outputs], lib: &[Outputs]) {
    assert_eq!(fmu.len(), lib.len(), "case {case}: row count");
    for (k, (a, b)) in fmu.iter().zip(lib).enumerate() {
        for c in all_columns() {
            let (x, y) = ((c.get)(a), (c.get)(b));
            assert!(
                x.to_bits() == y.to_bits(),
                "case {case}, row {k} (t = {} s), column {}: FMU {x:e} vs library {y:e}",
                b.time_s,
                c.name
            );
        }
    }
}

fn through_fmu(case: &str, loads_through_inputs: bool, comm: Option<f64>) -> Vec<Outputs> {
    run_case_through_fmu(
        fmu_common::fmu_path(),
        &ScenarioSource::Case(case.into()),
        &FmuRunOptions {
            comm_step: comm,
            loads_through_inputs,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("case {case} through the FMU: {e:#}"))
}

#[test]
fn case_2_full_8_hours_is_bit_identical() {
    let lib = library_rows("2");
    assert_eq!(lib.len(), 481);
    let fmu = through_fmu("2", false, Some(60.0));
    assert_bit_identical("2", &fmu, &lib);
}

#[test]
fn case_2_with_small_communication_steps_is_bit_identical() {
    // 1.5 s = 48 integration steps: the sub-stepping does not change the trajectory.
    let lib = library_rows("2");
    let fmu = through_fmu("2", false, Some(1.5));
    assert_bit_identical("2", &fmu, &lib);
}

#[test]
fn scheduled_loads_through_inputs_are_bit_identical() {
    for case in ["9A", "9B", "9C", "9D", "6C", "6D"] {
        let lib = library_rows(case);
        // 1 s lands on every switch time (1000, 1048, 2000 s).
        let fmu = through_fmu(case, true, Some(1.0));
        assert_bit_identical(case, &fmu, &lib);
    }
}

#[test]
fn scheduled_loads_with_the_chosen_step_and_internally_are_bit_identical() {
    for case in ["9D", "6C"] {
        let lib = library_rows(case);
        assert_bit_identical(case, &through_fmu(case, true, None), &lib);
        assert_bit_identical(case, &through_fmu(case, false, None), &lib);
    }
}

#[test]
fn instances_in_parallel_threads_are_independent() {
    let cases = ["2", "9D", "6C", "6D"];
    let handles: Vec<_> = cases
        .iter()
        .map(|c| {
            let c = c.to_string();
            std::thread::spawn(move || (c.clone(), through_fmu(&c, true, None)))
        })
        .collect();
    for h in handles {
        let (case, rows) = h.join().unwrap();
        assert_bit_identical(&case, &rows, &library_rows(&case));
    }
}

#[test]
fn scenario_file_parameter_runs_the_file() {
    let dir = std::env::temp_dir().join(format!("sixdof-fmu-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut sc = scenario::case("9C").unwrap();
    sc.run.duration_s = 3000.0;
    let path = dir.join("short-9C.toml");
    std::fs::write(&path, sc.to_toml()).unwrap();
    let fmu = run_case_through_fmu(
        fmu_common::fmu_path(),
        &ScenarioSource::File(path.clone()),
        &FmuRunOptions::default(),
    )
    .unwrap();
    let lib = Simulation::new(&sc, &DataDir::default_for_cli())
        .unwrap()
        .run(|_| {})
        .unwrap();
    assert_eq!(lib.len(), 51);
    assert_bit_identical("short 9C file", &fmu, &lib);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn model_rich_cases_for_an_hour_are_bit_identical() {
    // Harmonics (3B), third bodies (7D), atmosphere and drag (6B), everything (FULL): the
    // models read their data files from the FMU's resources/.
    for case in ["3B", "6B", "7D", "FULL"] {
        let mut sc = scenario::case(case).unwrap();
        sc.run.duration_s = 3600.0;
        let lib = Simulation::new(&sc, &DataDir::default_for_cli())
            .unwrap()
            .run(|_| {})
            .unwrap();
        let fmu = run_case_through_fmu(
            fmu_common::fmu_path(),
            &ScenarioSource::Case(case.into()),
            &FmuRunOptions {
                duration: Some(3600.0),
                ..Default::default()
            },
        )
        .unwrap_or_else(|e| panic!("case {case} through the FMU: {e:#}"));
        assert_bit_identical(case, &fmu, &lib);
    }
}

/// The `gravityField` parameter switches the field of a case: 3B with GEM-T1 (the field the
/// originating paper names), by its name in the FMU's resources and by an absolute path, is
/// bit-identical to the library running the scenario with `gravity.field` set likewise, and
/// differs from 3B's default GGM05C run.
#[test]
fn gravity_field_parameter_selects_the_field() {
    use fmi::fmi2::instance::{CoSimulation, Common};
    use std::ffi::CString;
    let f = fmu_common::fmu();
    let vr = |n: &str| f.vr(n).unwrap();
    let stop = 1800.0;
    let library = |field: &str| {
        let mut sc = scenario::case("3B").unwrap();
        sc.run.duration_s = stop;
        sc.gravity.field = field.into();
        let rows = Simulation::new(&sc, &DataDir::default_for_cli())
            .unwrap()
            .run(|_| {})
            .unwrap();
        rows.last().unwrap().r_j2000_m
    };
    let gemt1 = library("earth_GEMT1.gfc");
    let ggm05c = library("earth_GGM05C.gfc");
    let diff = (0..3)
        .map(|i| (gemt1[i] - ggm05c[i]).abs())
        .fold(0.0, f64::max);
    assert!(diff > 1e-2, "the fields differ at 1800 s by {diff} m only");
    let absolute = DataDir::default_for_cli()
        .file("earth_GEMT1.gfc")
        .display()
        .to_string();
    for (k, field) in ["earth_GEMT1.gfc", absolute.as_str()].iter().enumerate() {
        let mut inst = f.instantiate(&format!("gravity-field-{k}"), false).unwrap();
        Common::setup_experiment(&mut inst, None, 0.0, Some(stop)).unwrap();
        Common::enter_initialization_mode(&mut inst).unwrap();
        inst.set_string(&[vr("case")], &[CString::new("3B").unwrap()])
            .unwrap();
        let mut got = [CString::default()];
        inst.get_string(&[vr("gravityField")], &mut got).unwrap();
        assert_eq!(
            got[0].to_str().unwrap(),
            "earth_GGM05C.gfc",
            "3B's own field"
        );
        inst.set_string(&[vr("gravityField")], &[CString::new(*field).unwrap()])
            .unwrap();
        Common::exit_initialization_mode(&mut inst).unwrap();
        inst.get_string(&[vr("gravityField")], &mut got).unwrap();
        assert_eq!(got[0].to_str().unwrap(), *field);
        let mut t = 0.0;
        while t < stop {
            inst.do_step(t, 60.0, true).unwrap();
            t += 60.0;
        }
        let vrs = ["eiPosition_m_X", "eiPosition_m_Y", "eiPosition_m_Z"].map(vr);
        let mut r = [0.0; 3];
        inst.get_real(&vrs, &mut r).unwrap();
        for i in 0..3 {
            assert_eq!(r[i].to_bits(), gemt1[i].to_bits(), "{field}: component {i}");
        }
    }
}

#[test]
fn lunar_cases_through_the_fmu_are_bit_identical() {
    // Moon-centred (issue 17): CC08's 7 days and CC05A's 8 h with the Sun and Earth.
    for case in ["CC08", "CC05A"] {
        let lib = library_rows(case);
        assert_bit_identical(case, &through_fmu(case, false, None), &lib);
    }
}
